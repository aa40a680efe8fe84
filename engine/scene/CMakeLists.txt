# toonamp::scene: plays a scene file on the runtime and turns the world's output into what the
# renderer draws (strokes, trails, overlays, sprite meshes). No GPU code here.
file(GLOB TOONAMP_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(toonamp_scene STATIC ${TOONAMP_SCENE_SOURCES})
add_library(toonamp::scene ALIAS toonamp_scene)
target_include_directories(toonamp_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(toonamp_scene PUBLIC toonamp::io toonamp::toonamp PRIVATE toonamp_warnings)
