#!/usr/bin/env bash
# e2e.editor_session: the editor driven by real X input (xdotool) under Xvfb.
#   draw a circle (pen) -> lasso it into an object -> screenshot vs golden -> record a drag on the
#   radial menu's translate handle -> tap squash & stretch and slow-in/out -> Ctrl+S;
#   the saved scene holds that object, its motion (every move we sent) and those amplifiers;
#   undo back to the empty canvas, redo forward: saving again gives the same scene exactly;
#   Ctrl+Q quits cleanly with zero Vulkan validation messages (TOONAMP_VALIDATION=1).
# usage: editor_session.sh EDITOR_BINARY SOURCE_DIR
# TOONAMP_UPDATE_GOLDEN=1 writes the golden instead of comparing (review it by eye).
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
HERE="$SRC/tests/e2e"
GOLDEN="$HERE/golden/editor_lasso.png"
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}

source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
skip_without_editor_core "$EDITOR"
start_xvfb 101 160 -screen 0 1600x1000x24

SCENE="$TMP/scene.json"
# Started in $TMP with a relative path, so the toolbar shows the same "scene.json" every run.
EDITOR=$(realpath "$EDITOR")
(cd "$TMP" && exec "$EDITOR" scene.json --size 1280x720 --screenshot shot.png --log-input >editor.log 2>&1) &
EDITOR_PID=$!
WID=$(timeout 60 xdotool search --sync --name 'toonamp' | head -1) || fail "the editor window did not appear"
# No window manager: the window sits at the screen's origin. Window pixels = screen pixels + offset.
eval "$(xdotool getwindowgeometry --shell "$WID")"
OX=$X; OY=$Y
[ "$WIDTH" = 1280 ] && [ "$HEIGHT" = 720 ] || fail "window is ${WIDTH}x${HEIGHT}, expected 1280x720"

# Actions (key, layout, layout_when and jget are in lib/session.bash).
click() {  # click X Y (window pixels)
  xdotool mousemove --sync $(($1 + OX)) $(($2 + OY))
  sleep 0.3
  xdotool mousedown 1
  sleep 0.3
  xdotool mouseup 1
  sleep 0.4
}
# drag NAME CX CY R [DX]: press, a closed circle (or, with DX, a there-and-back run) of distinct
# points 25 ms apart, release. Writes the number of moves to $TMP/NAME.moves.
drag() {
  python3 - "$@" "$OX" "$OY" >"$TMP/$1.xdo" <<'EOF'
import math, sys
name, cx, cy, r = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
dx = float(sys.argv[5]) if len(sys.argv) > 7 else None
ox, oy = int(sys.argv[-2]), int(sys.argv[-1])
pts = []
if dx is None:
    n = 48
    pts = [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n + 1)]
else:
    n = 40  # right by dx along an arc of height r, and back
    for k in range(n + 1):
        u = k / n
        s = math.sin(math.pi * u)
        pts.append((cx + dx * s, cy - r * math.sin(2 * math.pi * u) * 0.5))
cmd, moves, last = [], 0, None
for i, (x, y) in enumerate(pts):
    p = (int(round(x)) + ox, int(round(y)) + oy)
    if p == last:
        continue
    cmd.append(f"mousemove {p[0]} {p[1]}")
    if i == 0:
        cmd.append("sleep 0.3 mousedown 1")
    else:
        moves += 1
    cmd.append("sleep 0.025")
    last = p
cmd.append("sleep 0.3 mouseup 1 sleep 0.4")
print(" ".join(cmd))
print(moves, file=sys.stderr)
EOF
  xdotool $(cat "$TMP/$1.xdo")
}
save() {  # Ctrl+S, then wait until the editor says the document is clean
  key ctrl+s
  for _ in $(seq 20); do
    [ "$(jget "$(layout)" 'str(d["dirty"]).lower()')" = false ] && return 0
    sleep 0.3
  done
  fail "Ctrl+S did not save (the document stays dirty)"
}

# Let the first frames (pipelines, fonts) settle; the pointer starts off the canvas.
sleep 3
xdotool mousemove --sync $((1100 + OX)) $((700 + OY))
sleep 0.5
[ -f "$SCENE" ] || fail "the editor did not create $SCENE"

# 1. A circle with the pen: canvas centre is window (480, 360) for a 640x480 canvas at 1280x720.
key p
drag circle 480 360 80 2>"$TMP/circle.moves"
# 2. Lasso it: the circle becomes an object, selected.
key l
drag lasso 480 360 140 2>"$TMP/lasso.moves"
L=$(layout_when 'd["objects"] == 1 and d["selected"] == 0')
[ "$(jget "$L" 'd["objects"]')" = 1 ] || fail "after the lasso: expected one object, layout $L"
[ "$(jget "$L" 'd["selected"]')" = 0 ] || fail "after the lasso: expected the object selected, layout $L"
# 3. Screenshot of this still state (no motion yet): compared with the golden at the end.
xdotool mousemove --sync $((1100 + OX)) $((700 + OY))
sleep 0.5
key F12
for _ in $(seq 50); do grep -q '^screenshot: ' "$TMP/editor.log" && break; sleep 0.1; done
grep -q '^screenshot: ' "$TMP/editor.log" || fail "F12 wrote no screenshot"
cp "$TMP/shot.png" "$TMP/lasso.png"

# 4. Record a drag on the translate handle (Select tool).
key v
L=$(layout_when '"translate" in d')
TX=$(jget "$L" 'int(round(d["translate"][0]))')
TY=$(jget "$L" 'int(round(d["translate"][1]))')
drag record "$TX" "$TY" 60 150 2>"$TMP/record.moves"
RECORD_MOVES=$(cat "$TMP/record.moves")
sleep 0.5
# 5. Tap the squash & stretch and slow-in/out icons: off before, on after.
L=$(layout_when 'd["icons"]["squash_stretch"] is not None and d["icons"]["slow_in_out"] is not None')
for a in squash_stretch slow_in_out; do
  [ "$(jget "$L" "'$a' in d['on']")" = False ] || fail "$a is already on before its icon is tapped: $L"
done
for a in squash_stretch slow_in_out; do
  CX=$(jget "$L" "int(round((d['icons']['$a'][0] + d['icons']['$a'][2]) / 2))")
  CY=$(jget "$L" "int(round((d['icons']['$a'][1] + d['icons']['$a'][3]) / 2))")
  click "$CX" "$CY"
done
xdotool mousemove --sync $((1100 + OX)) $((700 + OY))
L=$(layout_when "'squash_stretch' in d['on'] and 'slow_in_out' in d['on']")
for a in squash_stretch slow_in_out; do
  [ "$(jget "$L" "'$a' in d['on']")" = True ] || fail "tapping the $a icon did not turn it on: $L"
done
# 6. Save.
save
cp "$SCENE" "$TMP/first.json"
python3 - "$TMP/first.json" "$RECORD_MOVES" <<'EOF' || fail "the saved scene is not what was made"
import json, sys
d = json.load(open(sys.argv[1]))
moves = int(sys.argv[2])
objs = d.get("objects", [])
assert len(objs) == 1, f"expected 1 object, got {len(objs)}"
assert not d.get("strokes"), f"the circle should be in the object, not a still stroke: {len(d.get('strokes', []))} still strokes"
o = objs[0]
assert len(o.get("strokes", [])) == 1, f"expected the object to hold the circle, got {len(o.get('strokes', []))} strokes"
m = o.get("motion", {})
assert m.get("kind") == "translation", f"expected a recorded translation, got {m.get('kind')}"
samples = m.get("samples", [])
# Every move we sent while recording is a sample (plus the press): no input event dropped.
assert len(samples) >= moves + 1, f"{len(samples)} motion samples for {moves} moves sent: input was dropped"
times = [s[0] for s in samples]
assert all(b >= a for a, b in zip(times, times[1:])), "sample times go backwards"
assert times[-1] > 0.5, f"the recording lasted {times[-1]} s, expected about 1 s"
xs = [s[1] for s in samples]
assert max(xs) - min(xs) > 100, f"the recorded path spans {max(xs) - min(xs)} px in x, expected ~150"
amp = o.get("amplifiers", {})
assert amp.get("squash_stretch", {}).get("enabled") is True, f"squash & stretch not on: {amp}"
assert amp.get("slow_in_out", {}).get("enabled") is True, f"slow-in/out not on: {amp}"
print(f"saved scene ok: 1 object, {len(samples)} motion samples for {moves} moves, amplifiers {sorted(amp)}")
EOF

# 7. Undo back to the empty canvas (stroke, object, motion, two toggles = 5 steps, then more).
L=$(layout)
STEPS=$(jget "$L" 'd["undo"]')
[ "$STEPS" -ge 5 ] || fail "expected at least 5 undo steps, layout $L"
for _ in $(seq "$STEPS"); do key ctrl+z; done
key ctrl+z  # one more: nothing left to undo
L=$(layout_when 'd["objects"] == 0 and d["undo"] == 0')
[ "$(jget "$L" 'd["objects"]')" = 0 ] && [ "$(jget "$L" 'd["undo"]')" = 0 ] || fail "undo did not reach the empty canvas: $L"
save
python3 - "$SCENE" <<'EOF' || fail "after undoing everything the saved scene is not empty"
import json, sys
d = json.load(open(sys.argv[1]))
assert not d.get("objects") and not d.get("strokes"), f"{len(d.get('objects', []))} objects, {len(d.get('strokes', []))} strokes"
print("undo: back to the empty canvas")
EOF
# 8. Redo forward: the same scene, exactly.
for _ in $(seq "$STEPS"); do key ctrl+y; done
save
python3 - "$TMP/first.json" "$SCENE" <<'EOF' || fail "redo did not restore the saved scene exactly"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a == b, "the scenes differ"
print("redo: the saved scene is restored exactly")
EOF

# 9. Quit; the editor reports validation messages and its input counts on the way out.
key ctrl+q
expect_clean_exit "Ctrl+Q"
grep '^input: ' "$TMP/editor.log" || true

# 10. The screenshot against the golden (review a new golden by eye before committing it).
if [ "${TOONAMP_UPDATE_GOLDEN:-0}" = 1 ]; then
  mkdir -p "$(dirname "$GOLDEN")"
  cp "$TMP/lasso.png" "$GOLDEN"
  echo "golden written: $GOLDEN"
else
  [ -f "$GOLDEN" ] || fail "no golden $GOLDEN (run with TOONAMP_UPDATE_GOLDEN=1 and review it)"
  python3 "$HERE/pngdiff.py" "$TMP/lasso.png" "$GOLDEN" --channel 40 --fraction 0.0008 --diff "$TMP/diff.pgm" ||
    fail "the screenshot differs from $GOLDEN (kept in $TMP: lasso.png, diff.pgm)"
fi
echo "PASS"
