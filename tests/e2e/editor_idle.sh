#!/usr/bin/env bash
# e2e.editor_idle: an editor with nothing to animate waits for events. On an empty canvas, with
# no input, it uses under 5 % of a core over 10 s (read from /proc: user + system time); a key
# still draws a frame at once (F12's screenshot appears); and with a scene playing it draws
# every frame again (well over 5 % of a core). Ctrl+Q quits cleanly.
# usage: editor_idle.sh EDITOR_BINARY SOURCE_DIR
set -euo pipefail

EDITOR=${1:?editor binary}
SRC=${2:?source dir}
export TOONAMP_VALIDATION=${TOONAMP_VALIDATION:-1}
source "$(dirname "$0")/lib/session.bash"
need Xvfb xdotool python3
skip_without_editor_core "$EDITOR"
# cpu_share SECONDS: the editor's CPU time over SECONDS, as a share of one core.
cpu_share() {
  python3 - "$EDITOR_PID" "$1" <<'PY'
import os, sys, time
pid, seconds = sys.argv[1], float(sys.argv[2])
def ticks():
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime, stime
a, t0 = ticks(), time.monotonic()
time.sleep(seconds)
b, t1 = ticks(), time.monotonic()
print(f"{(b - a) / os.sysconf('SC_CLK_TCK') / (t1 - t0):.4f}")
PY
}
start_xvfb 401 460 -screen 0 1600x1000x24
EDITOR=$(realpath "$EDITOR")
# start_editor ARGS...: the editor in $TMP (its output in editor.log), its window up and settled.
start_editor() {
  (cd "$TMP" && exec "$EDITOR" "$@" >editor.log 2>&1) &
  EDITOR_PID=$!
  timeout 60 xdotool search --sync --name 'toonamp' >/dev/null || fail "the editor window did not appear"
  sleep 3
}

# An empty canvas: nothing moves.
start_editor --size 1280x720 --screenshot idle.png
idle=$(cpu_share 10)
echo "empty canvas, no input, 10 s: $idle of a core"
python3 -c "import sys; sys.exit(0 if $idle < 0.05 else 1)" || fail "idle editor used $idle of a core (limit 0.05)"
xdotool mousemove --sync 700 400
press F12
for _ in $(seq 50); do grep -q '^screenshot: ' "$TMP/editor.log" && break; sleep 0.1; done
grep -q '^screenshot: ' "$TMP/editor.log" || fail "a key on an idle editor drew no frame"
press ctrl q
expect_clean_exit "Ctrl+Q"

# A scene that plays: every frame is drawn.
cp "$SRC/assets/scenes/bouncing_ball.json" "$TMP/ball.json"
start_editor ball.json --size 1280x720
playing=$(cpu_share 3)
echo "bouncing ball playing, no input, 3 s: $playing of a core"
python3 -c "import sys; sys.exit(0 if $playing > 0.15 else 1)" || fail "a playing scene used only $playing of a core: is it drawn?"
xdotool mousemove --sync 700 400
press ctrl q
expect_clean_exit "Ctrl+Q"
echo "PASS"
