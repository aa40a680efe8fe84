# The ImGui widgets driven headless: ImGui's own context, no renderer, simulated mouse input.
if(TARGET toonamp::imgui)
  file(GLOB IMGUI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  toonamp_gtest(toonamp-imgui-tests "${IMGUI_TEST_SOURCES}" "toonamp::imgui" imgui)
endif()
