# What the example checks share (included by check_juice.cmake and check_walk.cmake): runs
# ${PROGRAM} with the given arguments and fails the test unless it exited 0 (its own checks held),
# printed exactly <frames> lines matching <frame_line>, no NaN or infinity anywhere, and a
# summary matching <summary>; that summary line (<summary_line> picks it out) is shown.
#   check_example_output(<name> <frames> <frame_line> <summary> <summary_line> [program arguments...])
function(check_example_output name frames frame_line summary summary_line)
  execute_process(COMMAND ${PROGRAM} ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} exited with ${rc}\n${err}\n${out}")
  endif()
  string(REGEX MATCHALL "\n${frame_line}" lines "\n${out}")
  list(LENGTH lines count)
  if(NOT count EQUAL frames)
    message(FATAL_ERROR "${name} printed ${count} frame lines, expected ${frames}\n${out}")
  endif()
  if(out MATCHES "nan|inf")
    message(FATAL_ERROR "${name} printed a non-finite number\n${out}")
  endif()
  if(NOT out MATCHES "${summary}")
    message(FATAL_ERROR "${name}'s summary is not what was expected:\n${out}")
  endif()
  string(REGEX MATCH "${summary_line}" shown "${out}")
  message(STATUS "${shown}")
endfunction()
