cmake_minimum_required(VERSION 3.25)
project(toonamp VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Classical 2D animation principles as a per-frame runtime for games")

# As someone else's subproject (add_subdirectory), only the libraries are built by default, and
# nothing here changes the parent's build: no build type, output folders or definitions.
option(TOONAMP_BUILD_ENGINE "Build the Vulkan renderer, CLI and editor" ${PROJECT_IS_TOP_LEVEL})
option(TOONAMP_BUILD_IO "Build toonamp::io (scene JSON, BVH, glTF)" ON)
option(TOONAMP_BUILD_IMGUI "Build toonamp::imgui (Dear ImGui widgets that edit the settings live)" ${TOONAMP_BUILD_ENGINE})
if(TOONAMP_BUILD_ENGINE)
  set(TOONAMP_BUILD_IMGUI ON)  # the editor draws its panels with it
endif()
option(TOONAMP_BUILD_TESTS "Build tests and benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(TOONAMP_SANITIZE_TESTS "Also build the plugin's unit tests under AddressSanitizer + UBSan" ON)
option(TOONAMP_INSTALL "Install the libraries, headers, CMake package and pkg-config files" ${PROJECT_IS_TOP_LEVEL})
# BUILD_SHARED_LIBS (off by default) makes libtoonamp and libtoonamp_io shared libraries.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
  endif()
  # Every executable lands in build/bin.
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endif()

# GLM as our own sources use it. Directory-scoped, so a parent project and the installed
# package never see these; the public headers do not depend on them.
add_compile_definitions(GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)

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
elseif(TOONAMP_BUILD_IMGUI)
  add_subdirectory(engine/imgui)
endif()
if(TOONAMP_INSTALL)
  include(cmake/install.cmake)
endif()
if(TOONAMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Programs that use toonamp as a game would (plain C; LÖVE through LuaJIT's FFI).
if(TOONAMP_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
