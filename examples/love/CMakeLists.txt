# The LÖVE game (main.lua and its modules; see README.md), run under Xvfb with the shared
# libtoonamp that consumer.build_shared installs (fixture consumer_shared):
#   e2e.love_pictures  30 vs 90 scripted frames: the screenshots show the jelly moving
#   e2e.love_landing   460 scripted frames: each landing squashes the outline, at rest it is
#                      round, trails in flight; the walker walks on, its style moves its pose
#                      (and no longer 1.5 s after its amount goes to 0), it hops once
#                      (set_clip); and a second run prints the same numbers
#   e2e.love_errors    no library, bad arguments, an unwritable screenshot: a non-zero exit and
#                      a message saying what (for the library: how to build one)
# Each runs e2e.sh, which says what it needs (love, Xvfb, python3) when it is missing.
set(shared_prefix ${PROJECT_BINARY_DIR}/tests/consumer/shared-prefix)
foreach(mode pictures landing errors)
  add_test(NAME e2e.love_${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e.sh ${mode} ${PROJECT_SOURCE_DIR} ${shared_prefix})
  set_tests_properties(e2e.love_${mode} PROPERTIES LABELS "e2e;examples" RUN_SERIAL TRUE TIMEOUT 300
    FIXTURES_REQUIRED consumer_shared PASS_REGULAR_EXPRESSION "PASS: e2e.love_${mode}")
endforeach()
