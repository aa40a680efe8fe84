# libFuzzer builds of the readers' fuzz entry points, configured by tests/CMakeLists.txt as a
# separate project with clang (-fsanitize=fuzzer,address,undefined) when clang++ is installed.
# Only what the readers use is compiled: the skeleton runtime and toonamp::io's reader sources,
# and for the scene reader the runtime core.
cmake_minimum_required(VERSION 3.25)
project(toonamp_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)

file(GLOB SKELETON_SOURCES CONFIGURE_DEPENDS ${ROOT}/plugin/src/skeleton/*.cpp)
add_library(toonamp_fuzz_readers STATIC ${SKELETON_SOURCES}
  ${ROOT}/plugin/io/src/bvh.cpp ${ROOT}/plugin/io/src/gltf.cpp ${ROOT}/plugin/io/src/json.cpp
  ${ROOT}/plugin/io/src/base64.cpp ${ROOT}/plugin/io/src/error.cpp)
target_include_directories(toonamp_fuzz_readers PUBLIC ${ROOT}/plugin/include ${ROOT}/plugin/io/include
  ${TOONAMP_GENERATED_INCLUDE}
  PRIVATE ${ROOT}/plugin/src ${ROOT}/plugin/io/src)
target_compile_definitions(toonamp_fuzz_readers PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(toonamp_fuzz_readers PUBLIC -g -O1 -ffp-contract=off -fsanitize=fuzzer-no-link ${SANITIZERS})

# The scene reader's entry point also builds and steps a world: the runtime core as well.
# Every source of the core but the skeletal ones (already in the readers' library).
file(GLOB_RECURSE RUNTIME_SOURCES CONFIGURE_DEPENDS ${ROOT}/plugin/src/*.cpp)
list(FILTER RUNTIME_SOURCES EXCLUDE REGEX "/plugin/src/skeleton/")
add_library(toonamp_fuzz_runtime STATIC ${RUNTIME_SOURCES} ${ROOT}/plugin/io/src/scene.cpp)
target_include_directories(toonamp_fuzz_runtime PRIVATE ${ROOT}/plugin/src ${ROOT}/plugin/io/src)
target_link_libraries(toonamp_fuzz_runtime PUBLIC toonamp_fuzz_readers)

foreach(reader bvh gltf scene)
  add_executable(toonamp-libfuzz-${reader} fuzz_${reader}.cpp)
  target_link_libraries(toonamp-libfuzz-${reader} PRIVATE $<IF:$<STREQUAL:${reader},scene>,toonamp_fuzz_runtime,toonamp_fuzz_readers>)
  target_link_options(toonamp-libfuzz-${reader} PRIVATE -fsanitize=fuzzer ${SANITIZERS})
endforeach()
