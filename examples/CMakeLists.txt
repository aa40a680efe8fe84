# Programs that use toonamp as a game would, each run as a test:
#   examples.c_juice   c/juice.c, a plain C99 program over toonamp_c.h: a hopping ball, its
#                      numbers per frame checked (c/check_juice.cmake)
add_executable(toonamp-example-juice c/juice.c)
set_target_properties(toonamp-example-juice PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(toonamp-example-juice PRIVATE -pedantic -Wall -Wextra -Werror)
target_link_libraries(toonamp-example-juice PRIVATE toonamp::toonamp m)
add_test(NAME examples.c_juice
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:toonamp-example-juice> -P ${CMAKE_CURRENT_SOURCE_DIR}/c/check_juice.cmake)
set_tests_properties(examples.c_juice PROPERTIES LABELS examples TIMEOUT 60)

# Examples with their own list (the LÖVE game, love/).
foreach(dir love)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
