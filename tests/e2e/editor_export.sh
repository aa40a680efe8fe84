#!/usr/bin/env bash
# e2e.editor_export: Ctrl+E and Enter in the export prompt make the editor's shell render the
# open scene's loop offscreen (with the same stroke renderer the window uses) into a looping
# GIF next to the scene; the window keeps drawing afterwards and Ctrl+Q quits with zero Vulkan
# validation messages (the export must not free what the last frame still reads).
# usage: editor_export.sh EDITOR_BINARY SOURCE_DIR
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}
source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
skip_without_editor_core "$EDITOR"
start_xvfb 281 340 -screen 0 1600x1000x24

cp "$SRC/assets/scenes/bouncing_ball.json" "$TMP/ball.json"
EDITOR=$(realpath "$EDITOR")
(cd "$TMP" && exec "$EDITOR" ball.json --size 1280x720 --screenshot after.png >editor.log 2>&1) &
EDITOR_PID=$!
timeout 60 xdotool search --sync --name 'toonamp' >/dev/null || fail "the editor window did not appear"
sleep 3
xdotool mousemove --sync 1100 700
press ctrl e       # the export prompt, the path defaulting to ball.gif (the scene's name, .gif)
press Return
for _ in $(seq 300); do [ -s "$TMP/ball.gif" ] && break; sleep 0.1; done
[ -s "$TMP/ball.gif" ] || fail "no GIF was exported"
sleep 1
press F12         # the window still draws after the export
for _ in $(seq 50); do grep -q '^screenshot: ' "$TMP/editor.log" && break; sleep 0.1; done
grep -q '^screenshot: ' "$TMP/editor.log" || fail "no frame after the export"
press ctrl q
expect_clean_exit "Ctrl+Q"
python3 - "$TMP/ball.gif" <<'PY' || fail "the export is not a looping multi-frame GIF"
import sys
d = open(sys.argv[1], "rb").read()
assert d[:6] in (b"GIF89a", b"GIF87a"), d[:6]
assert b"NETSCAPE2.0" in d, "no loop extension"
frames = d.count(b"\x21\xf9\x04")  # graphic control extensions, one per frame
assert frames >= 10, f"{frames} frames"
print(f"exported GIF: {len(d)} bytes, {frames} frames, looping")
PY
echo "PASS"
