# toonamp: the command-line tool (render scenes, later clips and bakes). Target name differs
# from the plugin's library target; the binary is build/bin/toonamp.
add_executable(toonamp-cli toonamp_cli.cpp cli_args.cpp)
set_target_properties(toonamp-cli PROPERTIES OUTPUT_NAME toonamp)
target_link_libraries(toonamp-cli PRIVATE toonamp::render toonamp::scene toonamp::io toonamp::toonamp toonamp_warnings)
