#!/usr/bin/env bash
# e2e.window_resize: the editor's swapchain follows the window. Under Xvfb, with a scene open,
# the window is resized smaller, larger and back (xdotool); after each resize F12 captures a
# frame of exactly the new size, showing the canvas (not black) and the toolbar; Ctrl+Q quits
# an unchanged document; zero Vulkan validation messages.
# usage: window_resize.sh EDITOR_BINARY SOURCE_DIR
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}
source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
start_xvfb 161 220 -screen 0 1600x1000x24

cp "$SRC/assets/scenes/bouncing_ball.json" "$TMP/ball.json"
"$EDITOR" "$TMP/ball.json" --size 1000x640 --screenshot "$TMP/shot.png" >"$TMP/editor.log" 2>&1 &
EDITOR_PID=$!
WID=$(timeout 60 xdotool search --sync --name 'toonamp' | head -1) || fail "the editor window did not appear"
sleep 3

shots=0
capture() {  # capture W H: F12, wait for the new screenshot line, check its size and content
  shots=$((shots + 1))
  xdotool keydown F12
  sleep 0.3
  xdotool keyup F12
  for _ in $(seq 100); do
    [ "$(grep -c '^screenshot: ' "$TMP/editor.log" || true)" -ge "$shots" ] && break
    sleep 0.1
  done
  local line
  line=$(grep '^screenshot: ' "$TMP/editor.log" | sed -n "${shots}p")
  [ -n "$line" ] || fail "F12 wrote no screenshot after resizing to $1x$2"
  echo "$line" | grep -q "($1x$2)" || fail "expected a $1x$2 frame after the resize, got: $line"
  python3 - "$TMP/shot.png" "$1" "$2" "$SRC/tests/e2e" <<'EOF' || fail "the $1x$2 frame does not show the canvas and toolbar"
import sys
sys.path.insert(0, sys.argv[4])
from pngdiff import read_png
w, h, c, px = read_png(sys.argv[1])
assert (w, h) == (int(sys.argv[2]), int(sys.argv[3])), (w, h)
def at(x, y):
    i = (y * w + x) * c
    return tuple(px[i:i + 3])
# The canvas (left) is the scene's light background, the toolbar (right edge) dark ImGui grey.
left = at(20, h // 2)
right = at(w - 20, h - 20)
assert sum(left) > 600, f"canvas pixel {left} is not the light background"
assert sum(right) < 150, f"toolbar pixel {right} is not ImGui's dark panel"
print(f"frame {w}x{h}: canvas {left}, toolbar {right}")
EOF
}

capture 1000 640
for size in "700 480" "1400 900" "1000 640"; do
  set -- $size
  xdotool windowsize --sync "$WID" "$1" "$2" || xdotool windowsize "$WID" "$1" "$2"
  sleep 1.5
  capture "$1" "$2"
done

# Quit (the document is unchanged). The close button itself needs a window manager to send
# WM_DELETE_WINDOW, which bare Xvfb has not; Ctrl+Q takes the same request_quit path.
xdotool keydown ctrl keydown q
sleep 0.3
xdotool keyup q keyup ctrl
expect_clean_exit "the close button"
echo "PASS"
