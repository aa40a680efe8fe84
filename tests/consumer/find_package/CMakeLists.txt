# A game's build that uses an installed toonamp: find_package against CMAKE_PREFIX_PATH, then the
# README's example linked to toonamp::toonamp alone. Built from scratch by ctest (consumer.*).
cmake_minimum_required(VERSION 3.25)
project(toonamp_consumer_find_package CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(toonamp 0.1 CONFIG REQUIRED COMPONENTS io)
foreach(t toonamp::toonamp toonamp::io)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "the installed package has no ${t}")
  endif()
endforeach()
if(NOT toonamp_VERSION VERSION_EQUAL TOONAMP_EXPECTED_VERSION)
  message(FATAL_ERROR "found toonamp ${toonamp_VERSION}, expected ${TOONAMP_EXPECTED_VERSION}")
endif()

include(${CMAKE_CURRENT_LIST_DIR}/../readme_example.cmake)
toonamp_readme_example(${CMAKE_CURRENT_BINARY_DIR} ${TOONAMP_README})
add_executable(readme_example ${CMAKE_CURRENT_LIST_DIR}/../readme_main.cpp)
target_include_directories(readme_example PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(readme_example PRIVATE -Wall -Wextra -Werror)
target_link_libraries(readme_example PRIVATE toonamp::toonamp)
