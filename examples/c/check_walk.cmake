# Runs the walk example (-DPROGRAM=path -DCLIP=path) and checks what it printed: it exits 0 (its
# own checks held: the amplified swing is wider, the teleport did not swing the head, every
# number finite), prints one line of numbers per frame for 200 frames, no NaN or infinity, and a
# summary with the swing's growth.
include(${CMAKE_CURRENT_LIST_DIR}/check_output.cmake)
check_example_output(walk 200
  "[0-9]+\\.[0-9]+  [0-9]+\\.[0-9]+ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+"
  "# the left hand swings [0-9.]+ units about the chest in the clip, [0-9.]+ amplified \\(x[0-9.]+\\)"
  "# the left hand[^\n]*"
  ${CLIP})
