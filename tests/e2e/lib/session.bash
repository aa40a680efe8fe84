# Shared set-up of the editor's end-to-end tests (sourced): a temporary folder, cleanup of the
# editor and Xvfb on exit, fail() that keeps the folder and shows the editor's output, and an
# Xvfb on a free display. Each test scans its own range of display numbers, so tests never
# collide even when run at once.

TMP=$(mktemp -d /tmp/toonamp-e2e.XXXXXX)
export XDG_CACHE_HOME="$TMP/cache"  # autosave of a never-saved document goes here, not to ~
XVFB_PID=""
EDITOR_PID=""
cleanup() {
  [ -n "$EDITOR_PID" ] && kill "$EDITOR_PID" 2>/dev/null || true
  [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null || true
  if [ "${KEEP_TMP:-0}" = 1 ]; then echo "kept $TMP"; else rm -rf "$TMP"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  echo "--- editor output ---"
  cat "$TMP/editor.log" 2>/dev/null || true
  KEEP_TMP=1
  exit 1
}

# need TOOL...: stops the test (failed, naming the Debian package) unless every tool is there.
need() {
  local tool package
  for tool in "$@"; do
    case $tool in Xvfb) package=xvfb ;; xprop) package=x11-utils ;; *) package=$tool ;; esac
    command -v "$tool" >/dev/null || { echo "FAIL: this test needs '$tool' (Debian: $package)"; exit 1; }
  done
}
# skip_without_editor_core EDITOR: a viewer-only build (no editor core) has nothing to drive.
skip_without_editor_core() {
  if ! "$1" --version | grep -q '(editor)'; then
    echo "SKIP: $1 was built without the editor core: $("$1" --version)"
    exit 0
  fi
}
# expect_clean_exit WHAT: the editor quits within 10 s of WHAT (e.g. "Ctrl+Q"), with exit code 0
# and zero Vulkan validation messages in its log.
expect_clean_exit() {
  for _ in $(seq 100); do kill -0 "$EDITOR_PID" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$EDITOR_PID" 2>/dev/null; then fail "$1 did not quit"; fi
  set +e
  wait "$EDITOR_PID"
  RC=$?
  set -e
  EDITOR_PID=""
  [ "$RC" = 0 ] || fail "the editor exited with $RC"
  grep -q ' 0 Vulkan validation messages' "$TMP/editor.log" || fail "validation messages reported"
}

# start_xvfb FIRST LAST [Xvfb options...]: the first free display in FIRST..LAST; sets DISPLAY.
start_xvfb() {
  local first=$1 last=$2 n
  shift 2
  DISP=""
  for n in $(seq "$first" "$last"); do
    if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then DISP=$n; break; fi
  done
  [ -n "$DISP" ] || fail "no free X display number in $first..$last"
  Xvfb ":$DISP" "$@" -nolisten tcp >"$TMP/xvfb.log" 2>&1 &
  XVFB_PID=$!
  export DISPLAY=":$DISP"
  for _ in $(seq 100); do [ -e "/tmp/.X11-unix/X$DISP" ] && break; sleep 0.1; done
  [ -e "/tmp/.X11-unix/X$DISP" ] || fail "Xvfb did not start: $(cat "$TMP/xvfb.log")"
}

# Input and the editor's layout, for tests that drive a running editor (its log in
# $TMP/editor.log). Keys are held for a while: ImGui 1.86 sees a key only if it is down at a
# frame start.
key() {  # key CHORD..., e.g. key ctrl+s
  for chord in "$@"; do
    IFS=+ read -ra parts <<<"$chord"
    xdotool keydown "${parts[@]}"
    sleep 0.3
    local rev=()
    for ((i = ${#parts[@]} - 1; i >= 0; i--)); do rev+=("${parts[i]}"); done
    xdotool keyup "${rev[@]}"
    sleep 0.3
  done
}
key_then_line() {  # key_then_line KEY WORD: presses KEY, waits (5 s at most) for a new "WORD: " log line
  local before
  before=$(grep -c "^$2: " "$TMP/editor.log" || true)
  key "$1"
  for _ in $(seq 50); do
    [ "$(grep -c "^$2: " "$TMP/editor.log" || true)" -gt "$before" ] && break
    sleep 0.1
  done
}
layout() {  # prints the editor's layout JSON (F11)
  key_then_line F11 layout
  grep '^layout: ' "$TMP/editor.log" | tail -1 | sed 's/^layout: //'
}
jget() { python3 -c "import json,sys; d=json.loads(sys.argv[1]); print($2)" "$1"; }
# layout_when EXPR: the layout once the Python expression EXPR (of the layout d) is true. On a
# busy machine the editor may take a few frames to open a file or to lay out what an input
# changed; after ~15 s this gives the last layout anyway, and the caller's check fails with it.
layout_when() {
  local L=""
  for _ in $(seq 30); do
    L=$(layout)
    [ "$(jget "$L" "$1" 2>/dev/null || true)" = True ] && break
    sleep 0.2
  done
  printf '%s\n' "$L"
}

# press KEY...: the keys held together for a while (ImGui 1.86 samples keys once a frame), then
# released in reverse order, and a moment for the editor to act on them.
press() {
  xdotool keydown "$@"
  sleep 0.3
  local rev=() i
  for ((i = $#; i >= 1; i--)); do rev+=("${!i}"); done
  xdotool keyup "${rev[@]}"
  sleep 0.5
}
