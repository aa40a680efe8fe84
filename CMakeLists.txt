cmake_minimum_required(VERSION 3.25)
project(toonamp VERSION 0.1.0 LANGUAGES C CXX)

option(TOONAMP_BUILD_ENGINE "Build the Vulkan renderer, CLI and editor" ON)
option(TOONAMP_BUILD_IO "Build toonamp::io (scene JSON, BVH, glTF)" ON)
option(TOONAMP_BUILD_TESTS "Build tests and benchmarks" ON)
option(TOONAMP_SANITIZE_TESTS "Also build the plugin's unit tests under AddressSanitizer + UBSan" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Every executable lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings on and clean; deterministic floating point (no fused multiply-add contraction). No
# errno from maths functions: nothing reads it, and it keeps std::sqrt out of vector loops (the
# results are the same: IEEE square roots are correctly rounded scalar or vector).
add_library(toonamp_warnings INTERFACE)
target_compile_options(toonamp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
add_library(toonamp_determinism INTERFACE)
target_compile_options(toonamp_determinism INTERFACE -ffp-contract=off -fno-math-errno)

add_subdirectory(third_party)
add_subdirectory(plugin)
if(TOONAMP_BUILD_ENGINE)
  add_subdirectory(shaders)
  add_subdirectory(engine)
endif()
if(TOONAMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Programs that use toonamp as a game would (plain C; LÖVE through LuaJIT's FFI).
if(TOONAMP_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
