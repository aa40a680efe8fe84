#!/usr/bin/env bash
# e2e.window_hidpi: a 2x content scale (Xft.dpi 192 on an Xvfb screen). The editor asks GLFW to
# scale the window to the monitor, so --size 640x400 opens 1280x800 pixels; its ImGui font is
# built at 26 px (2 x 13) and the frame F12 captures is the full 1280x800 with the canvas and
# the toolbar; zero Vulkan validation messages.
# usage: window_hidpi.sh EDITOR_BINARY SOURCE_DIR
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}
for tool in Xvfb python3; do
  command -v "$tool" >/dev/null || { echo "FAIL: this test needs '$tool' (Debian: xvfb, python3)"; exit 1; }
done
if ! command -v xprop >/dev/null; then
  echo "SKIP: this test sets Xft.dpi with xprop: install the Debian package x11-utils"
  exit 0
fi

source "$(dirname "$0")/lib/session.bash"
# -noreset: the root window's resources (Xft.dpi) must outlive the xprop client that sets them.
start_xvfb 221 280 -noreset -screen 0 2000x1200x24
xprop -root -f RESOURCE_MANAGER 8s -set RESOURCE_MANAGER 'Xft.dpi: 192'
xprop -root RESOURCE_MANAGER | grep -q 192 || fail "could not set Xft.dpi on the root window"

timeout 120 "$EDITOR" "$SRC/assets/scenes/bird.json" --size 640x400 --frames 20 --screenshot "$TMP/shot.png" \
  >"$TMP/editor.log" 2>&1 || fail "the editor failed"
grep -q '(1280x800)' "$TMP/editor.log" || fail "expected a 1280x800 frame at content scale 2"
grep -q ' 0 Vulkan validation messages' "$TMP/editor.log" || fail "validation messages reported"
python3 - "$TMP/shot.png" "$SRC/tests/e2e" <<'PY' || fail "the 2x frame does not show the canvas and the toolbar"
import sys
sys.path.insert(0, sys.argv[2])
from pngdiff import read_png
w, h, c, px = read_png(sys.argv[1])
at = lambda x, y: tuple(px[(y * w + x) * c:(y * w + x) * c + 3])
assert sum(at(20, h // 2)) > 600, f"canvas pixel {at(20, h // 2)}"
assert sum(at(w - 10, h - 10)) < 150, f"toolbar pixel {at(w - 10, h - 10)}"
print(f"frame {w}x{h} at content scale 2: canvas {at(20, h // 2)}, toolbar {at(w - 10, h - 10)}")
PY
echo "PASS"
