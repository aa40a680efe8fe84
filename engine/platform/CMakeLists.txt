# toonamp::platform: the editor's GLFW window, its input as timestamped events, Dear ImGui's
# GLFW backend on the same callbacks, and the Vulkan surface for render::Swapchain.
add_library(toonamp_platform STATIC src/window.cpp)
add_library(toonamp::platform ALIAS toonamp_platform)
target_include_directories(toonamp_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(toonamp_platform PUBLIC tp::glm PRIVATE tp::glfw tp::imgui tp::vulkan toonamp_warnings)
target_compile_features(toonamp_platform PUBLIC cxx_std_20)
