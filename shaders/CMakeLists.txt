# GLSL 450 -> SPIR-V at build time, embedded in the binary as uint32 arrays.
# glslangValidator prints "ERROR: file:line: message", and the build fails on it.
file(GLOB TOONAMP_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/include/toonamp/shaders)
set(headers "")
foreach(src IN LISTS TOONAMP_SHADER_SOURCES)
  get_filename_component(file ${src} NAME)
  string(REPLACE "." "_" var "${file}")
  set(out ${out_dir}/${file}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.2 --vn spv_${var} -o ${out} ${src}
    DEPENDS ${src}
    COMMENT "Compiling shader ${file}"
    VERBATIM)
  list(APPEND headers ${out})
endforeach()
add_custom_target(toonamp_shaders_spirv DEPENDS ${headers})
add_library(toonamp_shaders INTERFACE)
add_library(toonamp::shaders ALIAS toonamp_shaders)
target_include_directories(toonamp_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
add_dependencies(toonamp_shaders toonamp_shaders_spirv)
