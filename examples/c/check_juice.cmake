# Runs the juice example (-DPROGRAM=path) and checks what it printed: it exits 0 (its own checks
# of the squash, stretch and trails held), prints one line of numbers per frame for 300 frames,
# no NaN or infinity anywhere, and its summary says every judged landing squashed.
include(${CMAKE_CURRENT_LIST_DIR}/check_output.cmake)
check_example_output(juice 300
  "[0-9]+\\.[0-9]+ +-?[0-9.]+ +-?[0-9.]+ +[0-9.]+ +[0-9]+"
  "# 3 landings, 3 of 3 squashed"
  "# [^\n]*landings[^\n]*")
