# toonamp::editor: the editor's document, tools, undo and Dear ImGui panels (the amplifier and
# profile controls are toonamp::imgui's, the ones a game's overlay uses). No window, no GPU:
# the shell (engine/app) owns GLFW and Vulkan and feeds this library input and ImGui frames.
file(GLOB TOONAMP_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(toonamp_editor STATIC ${TOONAMP_EDITOR_SOURCES})
add_library(toonamp::editor ALIAS toonamp_editor)
target_include_directories(toonamp_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(toonamp_editor PUBLIC toonamp::scene toonamp::io toonamp::toonamp tp::imgui PRIVATE toonamp::imgui toonamp_warnings)
