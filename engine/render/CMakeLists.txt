# toonamp::render: Vulkan device, offscreen targets, the stroke pipeline, PNG (and GIF) files.
# Vulkan stays behind this target's headers: they include no Vulkan header, so a user of
# toonamp::render (the CLI, tests) is not tied to vulkan.h.
file(GLOB TOONAMP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(toonamp_render STATIC ${TOONAMP_RENDER_SOURCES})
add_library(toonamp::render ALIAS toonamp_render)
target_include_directories(toonamp_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(toonamp_render
  PUBLIC toonamp::toonamp tp::glm
  PRIVATE tp::vulkan tp::png tp::gif toonamp::shaders toonamp_warnings)
# swapchain.cpp draws Dear ImGui's draw data with ImGui's own Vulkan backend (libimgui-dev).
target_link_libraries(toonamp_render PRIVATE tp::imgui)
if(TARGET toonamp::io)
  # gif.cpp shares io's error helpers.
  target_link_libraries(toonamp_render PRIVATE toonamp::io)
endif()
target_compile_features(toonamp_render PUBLIC cxx_std_20)
