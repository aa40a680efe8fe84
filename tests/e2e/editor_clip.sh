#!/usr/bin/env bash
# e2e.editor_clip: a clip in the editor, driven by real X input (xdotool) under Xvfb.
#   `toonamp-editor walk.bvh` -> original | amplified side by side, the curve panel -> drag the red
#   amplitude handle up (C grows by the pixels dragged, the amplified character changes on the
#   next frame) -> F (foot lock) -> screenshot vs golden -> Ctrl+B, Enter: a baked BVH that reads
#   back (same hierarchy and frames, other motion) -> Ctrl+E, Enter: the clip as a looping GIF ->
#   undo / redo of both -> Ctrl+S: the clip's
#   settings saved beside the scene -> Ctrl+Q with zero Vulkan validation messages.
# Two short runs first check that it plays in a loop; then the clock is held (--fixed-dt 0): the
# characters stay at the clip's first frame, so the screenshot is the same every run.
# usage: editor_clip.sh EDITOR_BINARY SOURCE_DIR
# TOONAMP_UPDATE_GOLDEN=1 writes the golden instead of comparing (review it by eye).
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
HERE="$SRC/tests/e2e"
GOLDEN="$HERE/golden/editor_clip.png"
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}

source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
skip_without_editor_core "$EDITOR"
start_xvfb 341 400 -screen 0 1600x1000x24

# A malformed clip on the command line: exit 2 and file:line:column, before any window.
head -c 2000 "$SRC/assets/clips/walk.bvh" >"$TMP/truncated.bvh"
set +e
"$EDITOR" "$TMP/truncated.bvh" >"$TMP/bad.out" 2>&1
RC=$?
set -e
[ "$RC" = 2 ] || fail "a truncated clip exited with $RC, expected 2: $(cat "$TMP/bad.out")"
grep -Eq 'truncated\.bvh:[0-9]+:[0-9]+: ' "$TMP/bad.out" || fail "no file:line:column for the truncated clip: $(cat "$TMP/bad.out")"

# The clip is copied, so the bake (beside it by default) never writes into the source tree.
cp "$SRC/assets/clips/walk.bvh" "$TMP/walk.bvh"
EDITOR=$(realpath "$EDITOR")

# It plays in a loop: the last frame of 10 and of 20 frames 0.1 s apart show both characters
# elsewhere in their walk (both halves of the canvas change).
for n in 10 20; do
  (cd "$TMP" && "$EDITOR" walk.bvh --size 1280x720 --frames $n --fixed-dt 0.1 --screenshot play$n.png >play$n.log 2>&1) ||
    fail "a $n-frame run failed: $(cat "$TMP/play$n.log")"
done
python3 - "$HERE" "$TMP/play10.png" "$TMP/play20.png" <<'PY' || fail "the clip does not play (the characters did not move between frames 10 and 20)"
import sys
sys.path.insert(0, sys.argv[1])
from pngdiff import read_png
(w, h, c, a), (_, _, _, b) = read_png(sys.argv[2]), read_png(sys.argv[3])
def count(x0, x1):
    return sum(any(abs(a[(y * w + x) * c + k] - b[(y * w + x) * c + k]) > 40 for k in range(3))
               for y in range(0, 440) for x in range(x0, x1))
left, right = count(0, 440), count(500, 960)
print(f"playing: {left} pixels changed on the original side, {right} on the amplified side")
sys.exit(0 if left > 200 and right > 200 else 1)
PY
(cd "$TMP" && exec "$EDITOR" walk.bvh --size 1280x720 --fixed-dt 0 --screenshot shot.png >editor.log 2>&1) &
EDITOR_PID=$!
WID=$(timeout 60 xdotool search --sync --name 'toonamp' | head -1) || fail "the editor window did not appear"
eval "$(xdotool getwindowgeometry --shell "$WID")"
OX=$X; OY=$Y

shot() {  # shot NAME: F12, the window as $TMP/NAME.png
  key_then_line F12 screenshot
  cp "$TMP/shot.png" "$TMP/$1.png"
}
# The right half of the canvas (the amplified character) differs between two screenshots.
halves_differ() {
  python3 - "$HERE" "$1" "$2" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from pngdiff import read_png
(w, h, c, a), (_, _, _, b) = read_png(sys.argv[2]), read_png(sys.argv[3])
def count(x0, x1):
    n = 0
    for y in range(0, 440):
        for x in range(x0, x1):
            i = (y * w + x) * c
            n += any(abs(a[i + k] - b[i + k]) > 40 for k in range(3))
    return n
left, right = count(0, 440), count(500, 960)
print(f"changed pixels: original side {left}, amplified side {right}")
sys.exit(0 if right > 200 and left < 20 else 1)
PY
}

sleep 3
xdotool mousemove --sync $((1100 + OX)) $((700 + OY))
sleep 0.5
L=$(layout_when '"clip" in d')
[ "$(jget "$L" '"clip" in d')" = True ] || fail "walk.bvh did not open as a clip: $L"
C0=$(jget "$L" 'd["clip"]["exaggerate"]')
read -r HX HY <<<"$(jget "$L" '" ".join(str(round(v)) for v in d["clip"]["amplitude"])')"
shot before

# 1. Drag the red amplitude handle 40 px up, in small moves.
xdotool mousemove --sync $((HX + OX)) $((HY + OY))
sleep 0.3
xdotool mousedown 1
sleep 0.3
for k in $(seq 1 20); do xdotool mousemove $((HX + OX)) $((HY - 2 * k + OY)); sleep 0.03; done
sleep 0.3
xdotool mouseup 1
sleep 0.5
L=$(layout_when "d['clip']['exaggerate'] != $C0 and d['undo'] == 2")
C1=$(jget "$L" 'd["clip"]["exaggerate"]')
# The widget is 150 px high: the rest amplitude is 37.5 px, and 40 px more is 48 degrees more.
python3 -c "import sys; c0, c1 = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if abs(c1 - c0 - 48) < 1.5 else 1)" "$C0" "$C1" ||
  fail "dragging the amplitude handle 40 px up set C from $C0 to $C1 (expected +48)"
[ "$(jget "$L" 'd["undo"]')" = 2 ] || fail "the drag should be one undo step after the open: $L"
shot dragged
halves_differ "$TMP/before.png" "$TMP/dragged.png" || fail "the amplified character did not change with C (or the original did)"

# 2. Foot lock.
key f
L=$(layout_when 'd["clip"]["foot_lock"] is True')
[ "$(jget "$L" 'str(d["clip"]["foot_lock"]).lower()')" = true ] || fail "F did not turn the foot lock on: $L"
shot clip

# 3. Bake: Ctrl+B, Enter takes the default walk_amplified.bvh beside the clip.
key ctrl+b Return
for _ in $(seq 100); do [ -s "$TMP/walk_amplified.bvh" ] && break; sleep 0.1; done
[ -s "$TMP/walk_amplified.bvh" ] || fail "Ctrl+B, Enter baked nothing"
python3 - "$TMP/walk.bvh" "$TMP/walk_amplified.bvh" <<'PY' || fail "the baked BVH is not the walk, amplified"
import sys
def read(path):
    text = open(path).read()
    head, motion = text.split("MOTION", 1)
    lines = motion.strip().splitlines()
    frames = int(lines[0].split(":")[1])
    rows = [[float(v) for v in l.split()] for l in lines[2:] if l.strip()]
    joints = [l.split()[1] for l in head.splitlines() if l.strip().split()[:1] in (["ROOT"], ["JOINT"])]
    return joints, frames, rows
j0, f0, r0 = read(sys.argv[1])
j1, f1, r1 = read(sys.argv[2])
assert j0 == j1, "hierarchy differs"
assert f0 == f1 == len(r1), (f0, f1, len(r1))
diff = max(abs(a - b) for ra, rb in zip(r0, r1) for a, b in zip(ra[6:], rb[6:]))
assert diff > 5, f"largest rotation change {diff} degrees"
print(f"baked: {len(j1)} joints, {f1} frames, rotations changed up to {diff:.1f} degrees")
PY

# 3b. Ctrl+E while the clip shows exports it (original | amplified) as a looping GIF.
key ctrl+e Return
for _ in $(seq 600); do [ -s "$TMP/walk_amplified.gif" ] && break; sleep 0.1; done
[ -s "$TMP/walk_amplified.gif" ] || fail "Ctrl+E, Enter exported no clip GIF"
python3 - "$TMP/walk_amplified.gif" <<'PY' || fail "the clip export is not a looping multi-frame GIF"
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:6] in (b"GIF89a", b"GIF87a"), d[:6]
assert b"NETSCAPE2.0" in d, "no loop extension"
w, h = struct.unpack("<HH", d[6:10])
frames = d.count(b"\x21\xf9\x04")
assert frames >= 50 and (w, h) == (800, 360), (frames, w, h)
print(f"clip GIF: {w}x{h}, {frames} frames, looping")
PY

# 4. Undo the foot lock and the drag, redo both.
key ctrl+z ctrl+z
L=$(layout_when "d['clip']['exaggerate'] == $C0 and d['clip']['foot_lock'] is False")
[ "$(jget "$L" 'd["clip"]["exaggerate"]')" = "$C0" ] || fail "undo did not bring C back to $C0: $L"
[ "$(jget "$L" 'str(d["clip"]["foot_lock"]).lower()')" = false ] || fail "undo did not turn the foot lock off: $L"
key ctrl+y ctrl+shift+z
L=$(layout_when "d['clip']['exaggerate'] == $C1 and d['clip']['foot_lock'] is True")
[ "$(jget "$L" 'd["clip"]["exaggerate"]')" = "$C1" ] || fail "redo did not bring C back to $C1: $L"
[ "$(jget "$L" 'str(d["clip"]["foot_lock"]).lower()')" = true ] || fail "redo did not turn the foot lock on: $L"

# 5. Save (Ctrl+S asks for a file the first time: Enter takes scene.json): the clip rides beside it.
key ctrl+s Return
for _ in $(seq 50); do [ -s "$TMP/scene.json.clip.json" ] && break; sleep 0.1; done
[ -s "$TMP/scene.json.clip.json" ] || fail "no clip settings saved beside scene.json"
python3 - "$TMP/scene.json.clip.json" "$C1" <<'PY' || fail "the saved clip settings are not the edited ones"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["toonamp_clip"] == 1 and d["path"].endswith("walk.bvh"), d
assert abs(d["exaggerate"] - float(sys.argv[2])) < 1e-3 and d["foot_lock"] is True, d
print("saved:", d)
PY

key ctrl+q
expect_clean_exit "Ctrl+Q"

# 6. The screenshot after the drag and the foot lock against the golden (review a new one by eye).
if [ "${TOONAMP_UPDATE_GOLDEN:-0}" = 1 ]; then
  mkdir -p "$(dirname "$GOLDEN")"
  cp "$TMP/clip.png" "$GOLDEN"
  echo "golden written: $GOLDEN"
else
  [ -f "$GOLDEN" ] || fail "no golden $GOLDEN (run with TOONAMP_UPDATE_GOLDEN=1 and review it)"
  python3 "$HERE/pngdiff.py" "$TMP/clip.png" "$GOLDEN" --channel 40 --fraction 0.002 --diff "$TMP/diff.pgm" ||
    fail "the screenshot differs from $GOLDEN (kept in $TMP: clip.png, diff.pgm)"
fi
echo "PASS"
