include(GoogleTest)

# Tests find the project's files and the shared data (../shared, absent in a user's fresh clone).
set(TOONAMP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared data (mocap, glTF); tests skip when absent")
add_library(toonamp_test_paths INTERFACE)
target_compile_definitions(toonamp_test_paths INTERFACE
  TOONAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TOONAMP_SHARED_DIR="${TOONAMP_SHARED_DIR}"
  TOONAMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(toonamp_test_paths INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# toonamp_gtest(NAME SOURCES LIBS [LABEL]) - one executable, tests discovered at build time.
function(toonamp_gtest name sources libs label)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${libs} tp::gtest tp::gtest_main toonamp_test_paths toonamp_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
    ENVIRONMENT "TOONAMP_VALIDATION=1;ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

file(GLOB_RECURSE PLUGIN_TEST_SOURCES CONFIGURE_DEPENDS unit/plugin/*.cpp)
toonamp_gtest(toonamp-unit "${PLUGIN_TEST_SOURCES}" "toonamp::toonamp" plugin)
if(TARGET toonamp-unit)  # white-box tests of the step's internal kernels (plugin/src)
  target_include_directories(toonamp-unit PRIVATE ${PROJECT_SOURCE_DIR}/plugin/src)
endif()
if(TOONAMP_SANITIZE_TESTS AND PLUGIN_TEST_SOURCES)
  # The same tests against the same sources built with ASan + UBSan; test names get an "asan." prefix.
  add_executable(toonamp-unit-asan ${PLUGIN_TEST_SOURCES})
  target_link_libraries(toonamp-unit-asan PRIVATE toonamp_asan tp::gtest tp::gtest_main toonamp_test_paths toonamp_warnings)
  target_include_directories(toonamp-unit-asan PRIVATE ${PROJECT_SOURCE_DIR}/plugin/src)
  gtest_discover_tests(toonamp-unit-asan DISCOVERY_TIMEOUT 120 TEST_PREFIX "asan." PROPERTIES LABELS plugin-asan
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# The include check must itself be able to fail: run it on a fixture that includes Vulkan.
add_test(NAME build.plugin_include_check_rejects_vulkan
  COMMAND ${CMAKE_COMMAND} -DROOTS=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_plugin -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake)
set_tests_properties(build.plugin_include_check_rejects_vulkan PROPERTIES WILL_FAIL TRUE LABELS build)
add_test(NAME build.plugin_include_check_passes_plugin
  COMMAND ${CMAKE_COMMAND} "-DROOTS=${PROJECT_SOURCE_DIR}/plugin/include/toonamp\;${PROJECT_SOURCE_DIR}/plugin/src" -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake)
set_tests_properties(build.plugin_include_check_passes_plugin PROPERTIES LABELS build)

# toonamp.h is the whole public C++ API: every public header of the core is in it.
add_test(NAME build.umbrella_header_includes_every_public_header
  COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/plugin/include -P ${PROJECT_SOURCE_DIR}/cmake/check_umbrella_header.cmake)
set_tests_properties(build.umbrella_header_includes_every_public_header PROPERTIES LABELS build)

if(TOONAMP_BUILD_IO)
  file(GLOB_RECURSE IO_TEST_SOURCES CONFIGURE_DEPENDS unit/io/*.cpp)
  toonamp_gtest(toonamp-io-tests "${IO_TEST_SOURCES}" "toonamp::io" io)

  # Fuzz entry points of the BVH and glTF readers (tests/fuzz): a deterministic mutation driver
  # in every build (under ASan + UBSan when the sanitizer tests are on), and libFuzzer builds
  # with clang when it is installed. Each runs as a ctest of a few seconds.
  set(TOONAMP_FUZZ_IO_SOURCES ${PROJECT_SOURCE_DIR}/plugin/io/src/bvh.cpp ${PROJECT_SOURCE_DIR}/plugin/io/src/gltf.cpp
      ${PROJECT_SOURCE_DIR}/plugin/io/src/json.cpp ${PROJECT_SOURCE_DIR}/plugin/io/src/base64.cpp
      ${PROJECT_SOURCE_DIR}/plugin/io/src/error.cpp)
  set(TOONAMP_FUZZ_SEEDS_bvh ${PROJECT_SOURCE_DIR}/assets/clips ${TOONAMP_SHARED_DIR}/data/mocap/edge_cases)
  set(TOONAMP_FUZZ_SEEDS_gltf ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/gltf ${TOONAMP_SHARED_DIR}/data/gltf)
  set(TOONAMP_FUZZ_SEEDS_scene ${PROJECT_SOURCE_DIR}/assets/scenes)
  set(TOONAMP_FUZZ_MUTANTS_bvh 500)   # per seed file: about a second each under ASan
  set(TOONAMP_FUZZ_MUTANTS_gltf 300)
  set(TOONAMP_FUZZ_MUTANTS_scene 1000)  # each mutant that parses also builds and steps a world
  foreach(reader bvh gltf scene)
    add_executable(toonamp-fuzz-${reader} fuzz/fuzz_${reader}.cpp fuzz/mutation_driver.cpp ${TOONAMP_FUZZ_IO_SOURCES}
      ${PROJECT_SOURCE_DIR}/plugin/io/src/scene.cpp)
    target_include_directories(toonamp-fuzz-${reader} PRIVATE ${PROJECT_SOURCE_DIR}/plugin/io/include ${PROJECT_SOURCE_DIR}/plugin/io/src)
    if(TARGET toonamp_asan)
      target_link_libraries(toonamp-fuzz-${reader} PRIVATE toonamp_asan toonamp_warnings)
    else()
      target_link_libraries(toonamp-fuzz-${reader} PRIVATE toonamp::toonamp toonamp_warnings)
    endif()
    add_test(NAME fuzz.${reader}_mutations COMMAND toonamp-fuzz-${reader} ${TOONAMP_FUZZ_MUTANTS_${reader}} ${TOONAMP_FUZZ_SEEDS_${reader}})
    set_tests_properties(fuzz.${reader}_mutations PROPERTIES LABELS fuzz TIMEOUT 120
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endforeach()

  find_program(TOONAMP_CLANGXX NAMES clang++ clang++-14)
  option(TOONAMP_LIBFUZZER "Build the readers' libFuzzer targets with clang (tests/fuzz)" ON)
  if(TOONAMP_LIBFUZZER AND TOONAMP_CLANGXX)
    include(ExternalProject)
    set(fuzz_args -DCMAKE_CXX_COMPILER=${TOONAMP_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DTOONAMP_GENERATED_INCLUDE=${TOONAMP_GENERATED_INCLUDE})
    if(CMAKE_CXX_COMPILER_LAUNCHER)
      list(APPEND fuzz_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
    endif()
    ExternalProject_Add(toonamp-libfuzzers SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
      BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz CMAKE_ARGS ${fuzz_args} INSTALL_COMMAND "" BUILD_ALWAYS ON)
    # A few seconds of coverage-guided fuzzing from the seeds (new inputs go to a scratch
    # corpus in the build tree); a crash, a leak or a broken promise fails the test.
    set(fuzz_dict_bvh ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/bvh.dict)
    set(fuzz_dict_gltf ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/gltf.dict)
    set(TOONAMP_LIBFUZZ_SEEDS_bvh ${PROJECT_SOURCE_DIR}/assets/clips)
    set(TOONAMP_LIBFUZZ_SEEDS_gltf ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/gltf)
    set(TOONAMP_LIBFUZZ_SEEDS_scene ${PROJECT_SOURCE_DIR}/assets/scenes)
    set(fuzz_dict_scene ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/scene.dict)
    if(IS_DIRECTORY ${TOONAMP_SHARED_DIR}/data/mocap/edge_cases)
      list(APPEND TOONAMP_LIBFUZZ_SEEDS_bvh ${TOONAMP_SHARED_DIR}/data/mocap/edge_cases)
    endif()
    if(IS_DIRECTORY ${TOONAMP_SHARED_DIR}/data/gltf/malformed)
      list(APPEND TOONAMP_LIBFUZZ_SEEDS_gltf ${TOONAMP_SHARED_DIR}/data/gltf/malformed)
    endif()
    foreach(reader bvh gltf scene)
      set(corpus ${CMAKE_BINARY_DIR}/fuzz/corpus-${reader})
      add_test(NAME fuzz.${reader}_libfuzzer
        COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_BINARY_DIR}/fuzz sh -c "mkdir -p ${corpus} && exec ./toonamp-libfuzz-${reader} -max_total_time=4 -seed=1 -max_len=65536 -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 -dict=${fuzz_dict_${reader}} ${corpus} ${TOONAMP_LIBFUZZ_SEEDS_${reader}}")
      set_tests_properties(fuzz.${reader}_libfuzzer PROPERTIES LABELS fuzz TIMEOUT 120)
    endforeach()
  endif()
endif()

if(TOONAMP_BUILD_ENGINE)
  file(GLOB_RECURSE RENDER_TEST_SOURCES CONFIGURE_DEPENDS unit/render/*.cpp golden/*.cpp)
  toonamp_gtest(toonamp-render-tests "${RENDER_TEST_SOURCES}" "toonamp::render;toonamp::scene;toonamp::io;tp::cairo;tp::gif" render)

  if(TARGET toonamp::editor)
    file(GLOB_RECURSE EDITOR_TEST_SOURCES CONFIGURE_DEPENDS unit/editor/*.cpp)
    toonamp_gtest(toonamp-editor-tests "${EDITOR_TEST_SOURCES}" "toonamp::editor" editor)
  endif()
  # End-to-end tests of the editor under Xvfb (tests/e2e/*.sh): ARGS editor binary, source dir.
  if(TARGET toonamp-editor)
    file(GLOB E2E_TESTS CONFIGURE_DEPENDS e2e/*.sh)
    foreach(t IN LISTS E2E_TESTS)
      get_filename_component(n ${t} NAME_WE)
      add_test(NAME e2e.${n} COMMAND bash ${t} $<TARGET_FILE:toonamp-editor> ${PROJECT_SOURCE_DIR})
      set_tests_properties(e2e.${n} PROPERTIES LABELS e2e RUN_SERIAL TRUE TIMEOUT 600 ENVIRONMENT "TOONAMP_VALIDATION=1")
    endforeach()
  endif()

  # CLI behaviour: exit codes, messages, no partial output (tests/cli/*.sh).
  file(GLOB CLI_TESTS CONFIGURE_DEPENDS cli/*.sh)
  foreach(t IN LISTS CLI_TESTS)
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME cli.${n} COMMAND bash ${t} $<TARGET_FILE:toonamp-cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${n} PROPERTIES LABELS cli ENVIRONMENT "TOONAMP_VALIDATION=1")
  endforeach()
endif()

file(GLOB_RECURSE BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
# bench_strokes.cpp times the renderer: it is built only with the engine; the rest needs the core.
if(NOT TOONAMP_BUILD_ENGINE)
  list(FILTER BENCH_SOURCES EXCLUDE REGEX "/bench_strokes\\.cpp$")
endif()
if(BENCH_SOURCES)
  add_executable(toonamp-bench ${BENCH_SOURCES})
  set(bench_libs toonamp::toonamp tp::benchmark toonamp_test_paths)
  if(TOONAMP_BUILD_ENGINE)
    list(APPEND bench_libs toonamp::render toonamp::io)
  endif()
  target_link_libraries(toonamp-bench PRIVATE ${bench_libs})
  # bench_kernel.cpp times the solver's internal passes (white-box, like toonamp-unit's kernel tests).
  target_include_directories(toonamp-bench PRIVATE ${PROJECT_SOURCE_DIR}/plugin/src)
  set_source_files_properties(bench/bench_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
endif()

# Areas with their own test lists: the C API (c_api/), the ImGui widgets (imgui/), outside
# projects that consume the installed or embedded library (consumer/).
foreach(dir c_api imgui consumer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# scripts/check-headers (run by scripts/test after the build) must itself be able to fail: with
# an install list that lacks GLM's package it names libglm-dev.
find_program(TOONAMP_PYTHON3 python3)
if(TOONAMP_PYTHON3 AND CMAKE_GENERATOR MATCHES "Ninja")
  add_test(NAME build.header_check_names_a_missing_package
    COMMAND ${TOONAMP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-headers ${PROJECT_BINARY_DIR} build-essential cmake)
  set_tests_properties(build.header_check_names_a_missing_package PROPERTIES LABELS build
    PASS_REGULAR_EXPRESSION "comes from 'libglm-dev', which the install list does not pull in")
endif()
