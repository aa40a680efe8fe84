#!/usr/bin/env bash
# The LÖVE game's end-to-end tests: the game runs under Xvfb (Mesa's software OpenGL) with a
# shared libtoonamp, scripted and at a fixed dt, as a player would see it.
#   pictures  30 and 90 frames, each saved with --screenshot: both 960x540 PNGs, and the
#             picture changed where the jelly was and where it went (check_pictures.py)
#   landing   460 frames with --print: every landing squashes the outline (width/height > 1.05
#             within 15 frames), a fast fall stretches it, at rest it is round (within 0.02 of 1)
#             and has no trails, trails show in flight, the skeletal passer-by walks on, its
#             learned style moves its pose away from its unstyled twin's (and no longer 1.5 s
#             after its amount goes to 0), and it hops once (set_clip to the jump clip and back)
#             (check_run.py); and the run is reproducible: a second, shorter run prints the
#             same numbers for its frames
#   errors    a library that is not there, bad arguments and an unwritable screenshot: each a
#             non-zero exit and a message saying what (for the library: how to build one)
# usage: e2e.sh pictures|landing|errors SOURCE_DIR SHARED_PREFIX
#   SHARED_PREFIX: where a shared libtoonamp is installed (its lib/ and include/)
set -euo pipefail

MODE=${1:?pictures, landing or errors}
SRC=${2:?source dir}
PREFIX=${3:?install prefix of a shared libtoonamp}
GAME="$SRC/examples/love"

fail() { echo "FAIL: $*"; KEEP_TMP=1; exit 1; }
for tool in love Xvfb python3; do
  command -v "$tool" >/dev/null || fail "this test needs '$tool' (Debian: $([ "$tool" = Xvfb ] && echo xvfb || echo "$tool"))"
done
LIB=$(find "$PREFIX" -name libtoonamp.so 2>/dev/null | head -n 1)
[ -n "$LIB" ] || fail "no libtoonamp.so under $PREFIX (the consumer.build_shared test installs one)"
export TOONAMP_LIBRARY="$LIB"

TMP=$(mktemp -d /tmp/toonamp-love.XXXXXX)
XVFB_PID=""
cleanup() {
  [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null || true
  if [ "${KEEP_TMP:-0}" = 1 ]; then echo "kept $TMP"; else rm -rf "$TMP"; fi
}
trap cleanup EXIT
# LÖVE's save folder and any cache go to the temporary folder, not to the home directory.
export XDG_DATA_HOME="$TMP/data" XDG_CACHE_HOME="$TMP/cache" XDG_RUNTIME_DIR="$TMP/run"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
export SDL_AUDIODRIVER=dummy

# A free X display in 170..199 (the editor's tests use lower numbers).
DISP=""
for n in $(seq 170 199); do
  if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then DISP=$n; break; fi
done
[ -n "$DISP" ] || fail "no free X display number in 170..199"
Xvfb ":$DISP" -screen 0 1024x768x24 -nolisten tcp >"$TMP/xvfb.log" 2>&1 &
XVFB_PID=$!
export DISPLAY=":$DISP"
for _ in $(seq 100); do [ -e "/tmp/.X11-unix/X$DISP" ] && break; sleep 0.1; done
[ -e "/tmp/.X11-unix/X$DISP" ] || fail "Xvfb did not start: $(cat "$TMP/xvfb.log")"

# play NAME ARGS...: runs the game; its stdout in $TMP/NAME.txt, its stderr in $TMP/NAME.err.
play() {
  local name=$1
  shift
  local rc=0
  timeout 120 love "$GAME" "$@" >"$TMP/$name.txt" 2>"$TMP/$name.err" || rc=$?
  if [ "$rc" != 0 ]; then
    echo "--- love's output ---"
    cat "$TMP/$name.txt" "$TMP/$name.err"
    fail "love $GAME $* exited with $rc"
  fi
}
# centre NAME FRAME: the jelly's centre "X Y" at FRAME in $TMP/NAME.txt.
centre() { awk -v f="$2" '$1 == "frame" && $2 == f { print $4, $6 }' "$TMP/$1.txt"; }

echo "library: $LIB"
case $MODE in
  pictures)
    play early --frames 30 --screenshot "$TMP/early.png" --print
    play late --frames 90 --screenshot "$TMP/late.png" --print
    for f in early late; do [ -s "$TMP/$f.png" ] || fail "--screenshot wrote no $TMP/$f.png"; done
    read -r X1 Y1 <<<"$(centre early 30)"
    read -r X2 Y2 <<<"$(centre late 90)"
    [ -n "$X1" ] && [ -n "$X2" ] || fail "--print gave no centre for frames 30 and 90"
    python3 "$GAME/check_pictures.py" "$TMP/early.png" "$TMP/late.png" 960 540 "$X1" "$Y1" "$X2" "$Y2" ||
      fail "the pictures at 30 and 90 frames do not show the jelly moving"
    ;;
  landing)
    play run --frames 460 --print
    python3 "$GAME/check_run.py" "$TMP/run.txt" --walker || fail "the run's numbers (above) are not what a player would see"
    play again --frames 120 --print
    diff <(grep '^frame' "$TMP/again.txt") <(grep '^frame' "$TMP/run.txt" | head -n 120) >"$TMP/diff.txt" ||
      fail "a second run printed other numbers for the same frames: $(head -n 4 "$TMP/diff.txt")"
    echo "a second run of 120 frames printed the same numbers"
    ;;
  errors)
    # refuses NAME EXPECTED ARGS...: love exits non-zero and says EXPECTED on stderr.
    refuses() {
      local name=$1 expected=$2 rc=0
      shift 2
      timeout 120 love "$GAME" "$@" >"$TMP/$name.txt" 2>"$TMP/$name.err" || rc=$?
      [ "$rc" != 0 ] || fail "love $GAME $* exited with 0; expected a failure"
      [ "$rc" != 124 ] || fail "love $GAME $* hung (killed after 120 s)"
      grep -qF -- "$expected" "$TMP/$name.err" || fail "love $GAME $* (exit $rc) did not say '$expected': $(cat "$TMP/$name.err")"
      echo "refused with exit $rc: $* -> $(grep -F -- "$expected" "$TMP/$name.err" | head -n 1)"
    }
    TOONAMP_LIBRARY=/nonexistent/libtoonamp.so refuses nolib "cmake -S . -B build-shared -DBUILD_SHARED_LIBS=ON" --frames 2
    refuses frames "--frames needs a whole number" --frames two
    refuses flag "unknown argument '--fast'" --frames 2 --fast
    refuses write "cannot write $TMP/no/such/folder/shot.png" --frames 2 --screenshot "$TMP/no/such/folder/shot.png"
    ;;
  *) fail "unknown mode '$MODE' (pictures, landing or errors)" ;;
esac
echo "PASS: e2e.love_$MODE"
