# libtoonamp: the engine-agnostic runtime. Links GLM only.
file(GLOB_RECURSE TOONAMP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# toonamp_core_library(NAME [OPTIONS...]): the core built with extra compile/link options,
# so the sanitizer variant compiles the very same sources.
function(toonamp_core_library name)
  add_library(${name} STATIC ${TOONAMP_CORE_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC tp::glm PRIVATE toonamp_warnings toonamp_determinism)
  target_compile_features(${name} PUBLIC cxx_std_20)
  if(ARGN)
    target_compile_options(${name} PUBLIC ${ARGN})
    target_link_options(${name} PUBLIC ${ARGN})
  endif()
endfunction()

toonamp_core_library(toonamp)
add_library(toonamp::toonamp ALIAS toonamp)
if(TOONAMP_BUILD_TESTS AND TOONAMP_SANITIZE_TESTS)
  toonamp_core_library(toonamp_asan -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
endif()

# The build fails if the core includes a Vulkan, GLFW, ImGui or JSON header.
add_custom_target(toonamp_check_plugin_includes ALL
  COMMAND ${CMAKE_COMMAND} "-DROOTS=${CMAKE_CURRENT_SOURCE_DIR}/include/toonamp\;${CMAKE_CURRENT_SOURCE_DIR}/src"
          -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake
  COMMENT "Checking that plugin/ includes no GPU, window, UI or JSON header")
add_dependencies(toonamp toonamp_check_plugin_includes)

if(TOONAMP_BUILD_IO)
  file(GLOB_RECURSE TOONAMP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
  add_library(toonamp_io STATIC ${TOONAMP_IO_SOURCES})
  add_library(toonamp::io ALIAS toonamp_io)
  target_include_directories(toonamp_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io/src)
  target_link_libraries(toonamp_io PUBLIC toonamp::toonamp PRIVATE tp::tinygltf toonamp_warnings)
endif()
