# toonamp::imgui: Dear ImGui widgets over the plain settings structs (every amplifier, motion
# profiles, the solver, the lattice) for a game's own debug overlay; the editor draws the same.
# Dear ImGui and the core only: no renderer, no window, no editor.
file(GLOB TOONAMP_IMGUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(toonamp_imgui STATIC ${TOONAMP_IMGUI_SOURCES})
add_library(toonamp::imgui ALIAS toonamp_imgui)
target_include_directories(toonamp_imgui PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The warnings are this build's business, not an installed consumer's.
target_link_libraries(toonamp_imgui PUBLIC toonamp::toonamp tp::imgui PRIVATE $<BUILD_INTERFACE:toonamp_warnings>)
target_compile_features(toonamp_imgui PUBLIC cxx_std_20)
# Installed as toonamp::imgui; position-independent so a game's shared library can hold it.
set_target_properties(toonamp_imgui PROPERTIES EXPORT_NAME imgui POSITION_INDEPENDENT_CODE ON)
