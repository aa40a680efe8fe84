add_subdirectory(render)
add_subdirectory(scene)
# toonamp::imgui (Dear ImGui widgets for the plain settings structs), then the editor: its model and panels (editor/, no window), the GLFW window (platform/).
foreach(dir imgui editor platform)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(app)
