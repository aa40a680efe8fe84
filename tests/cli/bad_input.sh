#!/usr/bin/env bash
# Bad input to `toonamp render`: one clear line on stderr naming what and where, exit code 2,
# and no output file left behind.
set -u
cli="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

good="$tmp/good.json"
printf '{"toonamp": 1, "canvas": {"width": 32, "height": 24},\n "strokes": [{"points": [[4, 4], [28, 20]]}]}\n' > "$good"
printf '{"toonamp": 1,\n  "strokes": [{"points": [[1, 2]]]\n}\n' > "$tmp/malformed.json"
printf '{"toonamp": 99}\n' > "$tmp/future.json"
printf '{"toonamp": 1, "strokes": [{"points": [[1, 2]], "colour": "#fff"}]}\n' > "$tmp/unknown_field.json"
mkdir "$tmp/a_directory.json"

# expect NAME PATTERN ARGS... : exit 2, exactly one stderr line matching PATTERN, no out.png.
expect() {
  local name="$1" pattern="$2"
  shift 2
  rm -f "$tmp/out.png"
  "$cli" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  local lines
  lines=$(wc -l <"$tmp/stderr")
  if [ "$rc" != 2 ]; then
    echo "FAIL $name: exit code $rc, expected 2"; failures=$((failures + 1))
  elif [ "$lines" != 1 ]; then
    echo "FAIL $name: $lines lines on stderr, expected 1:"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif ! grep -Eq -- "$pattern" "$tmp/stderr"; then
    echo "FAIL $name: stderr does not match '$pattern':"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif ls "$tmp" | grep -q '^out\.png'; then
    echo "FAIL $name: output file left behind"; failures=$((failures + 1))
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}

expect missing     "missing\.json: cannot open file"            render "$tmp/missing.json" --out "$tmp/out.png"
expect unreadable  "a_directory\.json: cannot read file"        render "$tmp/a_directory.json" --out "$tmp/out.png"
expect malformed   "malformed\.json:2:34: expected ',' or '}'"  render "$tmp/malformed.json" --out "$tmp/out.png"
expect version     "future\.json:1:13: unknown scene version 99" render "$tmp/future.json" --out "$tmp/out.png"
expect unknown     "unknown_field\.json:1:49: unknown field 'colour'" render "$tmp/unknown_field.json" --out "$tmp/out.png"
expect size_zero   "--size 0x0: each side must be between 1 and 16384" render "$good" --out "$tmp/out.png" --size 0x0
expect size_huge   "--size 100000x100000: each side must be"    render "$good" --out "$tmp/out.png" --size 100000x100000
expect size_area   "--size 16384x16384: that is"                render "$good" --out "$tmp/out.png" --size 16384x16384
expect size_text   "--size big: expected WIDTHxHEIGHT"          render "$good" --out "$tmp/out.png" --size big
expect no_out      "--out FILE.png is required"                 render "$good"
expect out_dir     "does not exist"                             render "$good" --out "$tmp/nowhere/out.png"
expect command     "unknown command 'rendr'"                    rendr "$good"
expect option      "unknown option --sise"                      render "$good" --out "$tmp/out.png" --sise 4x4

# And the good scene renders, replacing nothing but its own output.
rm -f "$tmp/out.png"
if "$cli" render "$good" --out "$tmp/out.png" --size 64x48 >/dev/null 2>"$tmp/stderr" && [ -s "$tmp/out.png" ]; then
  echo "ok   good scene rendered"
else
  echo "FAIL good scene: $(cat "$tmp/stderr")"; failures=$((failures + 1))
fi
if ls -a "$tmp" | grep -q 'tmp-'; then echo "FAIL temporary file left behind"; failures=$((failures + 1)); fi

[ "$failures" = 0 ]
