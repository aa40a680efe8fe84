# toonamp_readme_example(OUT_DIR README): extracts the C++ block under "## The API in 20 lines"
# of the README into OUT_DIR/readme_setup.inc (before "// every frame") and readme_frame.inc (the
# frame's lines), so the consumer tests compile exactly what the README shows.
function(toonamp_readme_example out_dir readme)
  file(READ ${readme} text)
  string(FIND "${text}" "## The API in 20 lines" at)
  if(at LESS 0)
    message(FATAL_ERROR "${readme}: no section '## The API in 20 lines'")
  endif()
  string(SUBSTRING "${text}" ${at} -1 text)
  string(FIND "${text}" "```cpp\n" open)
  if(open LESS 0)
    message(FATAL_ERROR "${readme}: the API section has no ```cpp block")
  endif()
  math(EXPR open "${open} + 7")
  string(SUBSTRING "${text}" ${open} -1 text)
  string(FIND "${text}" "```" close)
  string(SUBSTRING "${text}" 0 ${close} code)
  string(FIND "${code}" "// every frame" split)
  if(split LESS 0)
    message(FATAL_ERROR "${readme}: the API example has no '// every frame' line")
  endif()
  string(SUBSTRING "${code}" 0 ${split} setup)
  string(SUBSTRING "${code}" ${split} -1 frame)
  # The harness includes the headers itself; the example's own #include lines are dropped.
  string(REGEX REPLACE "#include[^\n]*\n" "" setup "${setup}")
  file(WRITE ${out_dir}/readme_setup.inc "${setup}")
  file(WRITE ${out_dir}/readme_frame.inc "${frame}")
endfunction()

# Script mode: cmake -DOUT=DIR -DREADME=FILE -P readme_example.cmake
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED OUT)
  toonamp_readme_example(${OUT} ${README})
endif()
