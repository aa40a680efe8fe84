# Runs the walk example (-DPROGRAM=path -DCLIP=path) and checks what it printed: it exits 0 (its
# own checks held: the amplified swing is wider, the teleport did not swing the head, every
# number finite), prints one line of numbers per frame for 200 frames, no NaN or infinity, and a
# summary with the swing's growth.
execute_process(COMMAND ${PROGRAM} ${CLIP} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "walk exited with ${rc}\n${err}\n${out}")
endif()
string(REGEX MATCHALL "\n[0-9]+\\.[0-9]+  [0-9]+\\.[0-9]+ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+" frames "\n${out}")
list(LENGTH frames count)
if(NOT count EQUAL 200)
  message(FATAL_ERROR "walk printed ${count} frame lines, expected 200\n${out}")
endif()
if(out MATCHES "nan|inf")
  message(FATAL_ERROR "walk printed a non-finite number\n${out}")
endif()
if(NOT out MATCHES "# the left hand swings [0-9.]+ units about the chest in the clip, [0-9.]+ amplified \\(x[0-9.]+\\)")
  message(FATAL_ERROR "walk's summary is not what was expected:\n${out}")
endif()
string(REGEX MATCH "# the left hand[^\n]*" summary "${out}")
message(STATUS "${summary}")
