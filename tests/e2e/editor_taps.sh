#!/usr/bin/env bash
# e2e.editor_taps: a key tapped faster than a frame registers. With a clip open, eight taps of F
# (xdotool sends each press and release back to back, well under a frame apart) each toggle the
# foot lock: the layout printed after each (F11) alternates on, off, on, ... (The document is
# left unsaved; the cleanup stops the editor.)
# usage: editor_taps.sh EDITOR_BINARY SOURCE_DIR
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}
source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
skip_without_editor_core "$EDITOR"
start_xvfb 461 520 -screen 0 1600x1000x24

cp "$SRC/assets/clips/walk.bvh" "$TMP/walk.bvh"
EDITOR=$(realpath "$EDITOR")
(cd "$TMP" && exec "$EDITOR" walk.bvh --size 1280x720 >editor.log 2>&1) &
EDITOR_PID=$!
timeout 60 xdotool search --sync --name 'toonamp' >/dev/null || fail "the editor window did not appear"
sleep 3
xdotool mousemove --sync 400 200
for i in 1 2 3 4 5 6 7 8; do
  xdotool key f  # press and release, back to back
  sleep 0.4
  press F11
  for _ in $(seq 30); do [ "$(grep -c "^layout: " "$TMP/editor.log")" -ge "$i" ] && break; sleep 0.1; done
  want=$([ $((i % 2)) = 1 ] && echo true || echo false)
  got=$(grep '^layout: ' "$TMP/editor.log" | sed -n "${i}p" | python3 -c 'import json, sys; print(str(json.loads(sys.stdin.read()[8:])["clip"]["foot_lock"]).lower())')
  [ "$got" = "$want" ] || fail "tap $i of F: foot lock is $got, expected $want (a tap was lost)"
done
echo "8 taps of F, each registered"
echo "PASS"
