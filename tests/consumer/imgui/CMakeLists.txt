# A game's own Dear ImGui debug overlay with toonamp's widgets from the installed package:
# find_package(toonamp COMPONENTS imgui), then a headless ImGui program (its own context, no
# renderer backend) that drags a slider of a live object and checks the world took the change.
cmake_minimum_required(VERSION 3.25)
project(toonamp_consumer_imgui CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(toonamp 0.1 CONFIG REQUIRED COMPONENTS imgui)
add_executable(overlay overlay.cpp)
target_compile_options(overlay PRIVATE -Wall -Wextra -Werror)
target_link_libraries(overlay PRIVATE toonamp::imgui)
