# Sourced by the CLI test scripts that run `toonamp` on bad and good input: their arguments (the
# CLI binary, the source tree), a scratch folder removed on exit, the failure count, the sample
# walk, and the checks `expect` (refused with exit 2 and one line) and `run` (written, quiet).
set -u
cli="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
walk="$src/assets/clips/walk.bvh"
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# expect NAME PATTERN OUTPUT ARGS... : exit 2, exactly one stderr line matching PATTERN, OUTPUT absent.
expect() {
  local name="$1" pattern="$2" out="$3"
  shift 3
  rm -f "$out"
  "$cli" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" != 2 ]; then
    fail "$name: exit code $rc, expected 2: $(cat "$tmp/stderr")"
  elif [ "$(wc -l <"$tmp/stderr")" != 1 ]; then
    fail "$name: $(wc -l <"$tmp/stderr") lines on stderr, expected 1: $(cat "$tmp/stderr")"
  elif ! grep -Eq -- "$pattern" "$tmp/stderr"; then
    fail "$name: stderr does not match '$pattern': $(cat "$tmp/stderr")"
  elif [ -e "$out" ]; then
    fail "$name: output file left behind"
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}

# run NAME OUT ARGS... : exit 0, OUT written, nothing on stderr.
run() {
  local name="$1" out="$2"
  shift 2
  if "$cli" "$@" >/dev/null 2>"$tmp/stderr" && [ -s "$out" ] && [ ! -s "$tmp/stderr" ]; then
    return 0
  fi
  fail "$name: $(cat "$tmp/stderr")"
  return 1
}
