# libtoonamp: the engine-agnostic runtime. Links GLM only.
file(GLOB_RECURSE TOONAMP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The files with hot loops build with -O3 -fno-trapping-math at any build type (GCC): -O2's
# vectoriser refuses runtime trip counts, and if-conversion of selects needs no-trapping-math.
# Neither changes a result bit. Options of the whole file, so the inline helpers of the headers
# it includes get them too (GCC will not inline a function built with other options into the
# hot loops).
set(TOONAMP_HOT_SOURCES
  src/amplifiers/anticipation.cpp src/amplifiers/arcs.cpp src/amplifiers/follow_through.cpp
  src/amplifiers/secondary_motion.cpp src/amplifiers/squash_stretch.cpp src/amplifiers/staging.cpp
  src/amplifiers/time_warp.cpp src/embedding.cpp src/goal_shape.cpp src/inversion_guard.cpp
  src/line_of_action.cpp src/solver.cpp src/world/outputs.cpp src/world/step.cpp)
list(TRANSFORM TOONAMP_HOT_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_source_files_properties(${TOONAMP_HOT_SOURCES} PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-O3>;$<$<CXX_COMPILER_ID:GNU>:-fno-trapping-math>")

# The version macros, generated from project(VERSION) into the build tree (and installed).
set(TOONAMP_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/generated/include)
set(TOONAMP_GENERATED_INCLUDE ${TOONAMP_GENERATED_INCLUDE} PARENT_SCOPE)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/include/toonamp/version_config.h.in
               ${TOONAMP_GENERATED_INCLUDE}/toonamp/version_config.h @ONLY)

# toonamp_core_library(NAME TYPE [OPTIONS...]): the core built with extra compile/link options,
# so the sanitizer variant compiles the very same sources. TYPE "" follows BUILD_SHARED_LIBS.
function(toonamp_core_library name type)
  add_library(${name} ${type} ${TOONAMP_CORE_SOURCES})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${TOONAMP_GENERATED_INCLUDE}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC glm::glm PRIVATE $<BUILD_INTERFACE:toonamp_warnings> $<BUILD_INTERFACE:toonamp_determinism>)
  target_compile_features(${name} PUBLIC cxx_std_20)
  if(ARGN)
    target_compile_options(${name} PUBLIC ${ARGN})
    target_link_options(${name} PUBLIC ${ARGN})
  endif()
endfunction()

# toonamp_public_library(NAME EXPORT_NAME): what a game links. Hidden symbols by default: only
# what the public headers mark TOONAMP_API leaves a shared library, and the version script
# keeps the template instantiations of other libraries (std::, glm::) inside it too.
function(toonamp_public_library name export_name)
  set_target_properties(${name} PROPERTIES
    EXPORT_NAME ${export_name}
    CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_compile_definitions(${name} PRIVATE TOONAMP_BUILDING)
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    target_compile_definitions(${name} PUBLIC TOONAMP_SHARED)
    target_link_options(${name} PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/toonamp.map")
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/toonamp.map)
  endif()
endfunction()

include(GNUInstallDirs)
toonamp_core_library(toonamp "")
toonamp_public_library(toonamp toonamp)
add_library(toonamp::toonamp ALIAS toonamp)
if(TOONAMP_BUILD_TESTS AND TOONAMP_SANITIZE_TESTS)
  toonamp_core_library(toonamp_asan STATIC -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
endif()

# The build fails if the core includes a Vulkan, GLFW, ImGui or JSON header.
if(PROJECT_IS_TOP_LEVEL)
  add_custom_target(toonamp_check_plugin_includes ALL
    COMMAND ${CMAKE_COMMAND} "-DROOTS=${CMAKE_CURRENT_SOURCE_DIR}/include/toonamp\;${CMAKE_CURRENT_SOURCE_DIR}/src"
            -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake
    COMMENT "Checking that plugin/ includes no GPU, window, UI or JSON header")
  add_dependencies(toonamp toonamp_check_plugin_includes)
endif()

if(TOONAMP_BUILD_IO)
  file(GLOB_RECURSE TOONAMP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
  add_library(toonamp_io ${TOONAMP_IO_SOURCES})
  add_library(toonamp::io ALIAS toonamp_io)
  toonamp_public_library(toonamp_io io)
  set_target_properties(toonamp_io PROPERTIES OUTPUT_NAME toonamp_io)
  target_include_directories(toonamp_io
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io/src)
  target_link_libraries(toonamp_io PUBLIC toonamp::toonamp PRIVATE $<BUILD_INTERFACE:toonamp_warnings>)
endif()
