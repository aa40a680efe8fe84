# The C API (toonamp/toonamp_c.h):
#   c_api.header_is_c99          the header alone compiles as C99, -pedantic, every warning an error
#   c_api.header_is_cxx          ... and as C++11 (bindings written in C++ include it too)
#   c_api.header_check_rejects_c11  the check can fail: a C11-only construct is refused
#   c_api.drive_ball             a C99 program drives a world through the header and checks numbers
#   toonamp-c-api-tests          gtest: defaults, bad input, C == C++ bit identity, memory
set(toonamp_c_header ${PROJECT_SOURCE_DIR}/plugin/include/toonamp/toonamp_c.h)
set(toonamp_c_includes -I${PROJECT_SOURCE_DIR}/plugin/include)
if(TOONAMP_GENERATED_INCLUDE)  # toonamp/version_config.h
  list(APPEND toonamp_c_includes -I${TOONAMP_GENERATED_INCLUDE})
endif()
set(toonamp_c99_flags -std=c99 -pedantic -Wall -Wextra -Werror -Wstrict-prototypes -Wmissing-prototypes)

add_test(NAME c_api.header_is_c99
  COMMAND ${CMAKE_C_COMPILER} ${toonamp_c99_flags} ${toonamp_c_includes} -fsyntax-only -x c ${toonamp_c_header})
add_test(NAME c_api.header_is_cxx
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++11 -pedantic -Wall -Wextra -Werror ${toonamp_c_includes} -fsyntax-only -x c++
          ${toonamp_c_header})
# The fixture is valid C11 (an anonymous union) but not C99: the same check must refuse it, and a
# C11 compile of it must pass (so the refusal is the C99 rule's, not a typo's).
add_test(NAME c_api.header_check_rejects_c11
  COMMAND ${CMAKE_C_COMPILER} ${toonamp_c99_flags} -fsyntax-only -x c ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/not_c99.h)
set_tests_properties(c_api.header_check_rejects_c11 PROPERTIES WILL_FAIL TRUE)
add_test(NAME c_api.header_check_fixture_is_c11
  COMMAND ${CMAKE_C_COMPILER} -std=c11 -pedantic -Wall -Wextra -Werror -fsyntax-only -x c
          ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/not_c99.h)
set_tests_properties(c_api.header_is_c99 c_api.header_is_cxx c_api.header_check_rejects_c11
  c_api.header_check_fixture_is_c11 PROPERTIES LABELS c_api)

# A plain C program, compiled as C99 with every warning an error.
add_executable(toonamp-c-api-drive drive_ball.c)
set_target_properties(toonamp-c-api-drive PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(toonamp-c-api-drive PRIVATE -pedantic -Wall -Wextra -Werror)
target_link_libraries(toonamp-c-api-drive PRIVATE toonamp::toonamp m)
add_test(NAME c_api.drive_ball COMMAND toonamp-c-api-drive)
set_tests_properties(c_api.drive_ball PROPERTIES LABELS c_api)

file(GLOB C_API_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER C_API_TEST_SOURCES EXCLUDE REGEX "_io_test\\.cpp$")  # those need toonamp::io (below)
# Counting and failing operator new: the unit tests' support, one copy in this binary too.
toonamp_gtest(toonamp-c-api-tests "${C_API_TEST_SOURCES};${PROJECT_SOURCE_DIR}/tests/unit/plugin/support/counting_allocator.cpp"
              "toonamp::toonamp" c_api)

# The skeletal half:
#   c_api.character_drive        a C99 program drives characters built from plain data (a style and
#                                set_clip among them)
#   toonamp-c-api-tests          (the character_*_test.cpp files) bad input, C == C++ identity (the
#                                style and set_clip too), memory
#   toonamp-c-api-io-tests       gtest over toonamp_io_c.h: BVH and glTF loads against the C++ readers,
#                                a style learned on a BVH walk's foot landings
#   c_api.io_header_is_c99       toonamp_io_c.h compiles as C99 too
add_executable(toonamp-c-api-character-drive character_drive.c)
set_target_properties(toonamp-c-api-character-drive PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(toonamp-c-api-character-drive PRIVATE -pedantic -Wall -Wextra -Werror)
target_link_libraries(toonamp-c-api-character-drive PRIVATE toonamp::toonamp m)
add_test(NAME c_api.character_drive COMMAND toonamp-c-api-character-drive)
set_tests_properties(c_api.character_drive PROPERTIES LABELS c_api)

# Loading clips (toonamp_io_c.h) needs the file readers of toonamp::io.
if(TARGET toonamp::io)
  file(GLOB C_API_IO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_io_test.cpp)
  toonamp_gtest(toonamp-c-api-io-tests "${C_API_IO_TEST_SOURCES}" "toonamp::io" c_api)
  add_test(NAME c_api.io_header_is_c99
    COMMAND ${CMAKE_C_COMPILER} ${toonamp_c99_flags} ${toonamp_c_includes} -I${PROJECT_SOURCE_DIR}/plugin/io/include
            -fsyntax-only -x c ${PROJECT_SOURCE_DIR}/plugin/io/include/toonamp/toonamp_io_c.h)
  set_tests_properties(c_api.io_header_is_c99 PROPERTIES LABELS c_api)
endif()

# examples/c/walk.c, a plain C99 program over toonamp_io_c.h: a BVH walk amplified, its numbers
# per frame checked (examples/c/check_walk.cmake). Built here, beside the C API's tests, as it
# needs toonamp::io.
if(TARGET toonamp::io)
  add_executable(toonamp-example-walk ${PROJECT_SOURCE_DIR}/examples/c/walk.c)
  set_target_properties(toonamp-example-walk PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(toonamp-example-walk PRIVATE -pedantic -Wall -Wextra -Werror)
  target_link_libraries(toonamp-example-walk PRIVATE toonamp::io m)
  add_test(NAME c_api.example_walk
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:toonamp-example-walk> -DCLIP=${PROJECT_SOURCE_DIR}/assets/clips/walk.bvh
            -P ${PROJECT_SOURCE_DIR}/examples/c/check_walk.cmake)
  set_tests_properties(c_api.example_walk PROPERTIES LABELS c_api)
endif()
