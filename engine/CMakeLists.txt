add_subdirectory(render)
add_subdirectory(scene)
# The editor: its model and panels (editor/, no window), the GLFW window (platform/).
foreach(dir editor platform)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(app)
