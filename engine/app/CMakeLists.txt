# toonamp: the command-line tool (render scenes, later clips and bakes). Target name differs
# from the plugin's library target; the binary is build/bin/toonamp.
add_executable(toonamp-cli toonamp_cli.cpp cli_args.cpp cli_help.cpp clip_command.cpp clip_render.cpp clip_framing.cpp
               style_options.cpp)
set_target_properties(toonamp-cli PROPERTIES OUTPUT_NAME toonamp)
target_link_libraries(toonamp-cli PRIVATE toonamp::render toonamp::scene toonamp::io toonamp::toonamp toonamp_warnings)

# toonamp-makeclip: writes our own clips (assets/clips/*.bvh) procedurally; see make_clip.cpp.
add_executable(toonamp-makeclip make_clip.cpp)
target_link_libraries(toonamp-makeclip PRIVATE toonamp::io toonamp::toonamp toonamp_warnings)

# toonamp-editor: the editor in a window (editor_shell.cpp: GLFW + Vulkan swapchain + Dear ImGui).
# With TOONAMP_EDITOR_CORE (default: on when the toonamp::editor target exists) it runs the
# editor core; without, a scene viewer, so the window and canvas path build on their own.
if(TARGET toonamp::editor AND TARGET toonamp::platform)
  set(toonamp_editor_core_default ON)
else()
  set(toonamp_editor_core_default OFF)
endif()
option(TOONAMP_EDITOR_CORE "Build toonamp-editor with the editor core (toonamp::editor)" ${toonamp_editor_core_default})
if(TARGET toonamp::platform)
  add_executable(toonamp-editor toonamp_editor.cpp editor_shell.cpp editor_content.cpp editor_viewer.cpp
                 editor_clip_preview.cpp clip_render.cpp clip_framing.cpp)
  target_link_libraries(toonamp-editor PRIVATE toonamp::platform toonamp::render toonamp::scene toonamp::io
                        toonamp::toonamp tp::imgui tp::glfw toonamp_warnings)
  # editor_shell.h uses the plain structs of the editor's contract header in both builds.
  target_include_directories(toonamp-editor PRIVATE ${PROJECT_SOURCE_DIR}/engine/editor/include)
  if(TOONAMP_EDITOR_CORE)
    target_link_libraries(toonamp-editor PRIVATE toonamp::editor)
    target_compile_definitions(toonamp-editor PRIVATE TOONAMP_EDITOR_CORE=1)
  endif()
endif()
