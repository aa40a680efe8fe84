#!/usr/bin/env bash
# Sprites in `toonamp render`: a scene whose sprite PNG is missing or broken is bad input (one
# line naming the file, exit 2, no output left behind); the sample sprite scene renders the jelly.
set -u
cli="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

sed 's|"image": *"[^"]*"|"image": "nothere.png"|' "$src/assets/scenes/sprite.json" >"$tmp/missing.json"
echo "not a png" >"$tmp/broken.png"
sed 's|"image": *"[^"]*"|"image": "broken.png"|' "$src/assets/scenes/sprite.json" >"$tmp/broken.json"

expect() {
  local name="$1" pattern="$2" out="$3"
  shift 3
  "$cli" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" != 2 ]; then
    echo "FAIL $name: exit code $rc, expected 2"; failures=$((failures + 1))
  elif [ "$(wc -l <"$tmp/stderr")" != 1 ] || ! grep -Eq -- "$pattern" "$tmp/stderr"; then
    echo "FAIL $name: stderr not one line matching '$pattern':"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif [ -e "$out" ]; then
    echo "FAIL $name: output file left behind"; failures=$((failures + 1))
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}

expect missing_png "nothere\.png: cannot open PNG" "$tmp/o.png" render "$tmp/missing.json" --out "$tmp/o.png"
expect missing_gif "nothere\.png: cannot open PNG" "$tmp/o.gif" render "$tmp/missing.json" --gif "$tmp/o.gif" --frames 2
expect broken_png  "broken\.png: cannot read PNG"  "$tmp/o.png" render "$tmp/broken.json" --out "$tmp/o.png"
expect sheet       "nothere\.png: cannot open PNG" "$tmp/s.png" sheet "$tmp/s.png" "$src/assets/scenes/sprite.json" "$tmp/missing.json"

if "$cli" render "$src/assets/scenes/sprite.json" --out "$tmp/jelly.png" --size 240x220 >/dev/null 2>"$tmp/stderr" &&
   [ -s "$tmp/jelly.png" ]; then
  echo "ok   the sprite scene renders"
else
  echo "FAIL sprite scene: $(cat "$tmp/stderr")"; failures=$((failures + 1))
fi

[ "$failures" = 0 ] && echo "all sprite input checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
