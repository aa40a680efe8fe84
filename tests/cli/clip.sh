#!/usr/bin/env bash
# `toonamp clip` and `toonamp bake`: bad input gets one line on stderr naming the file (and for a
# malformed file, file:line:col), exit code 2 and no output left behind; good clips render side
# by side and bake to a BVH that reads back; no progress bar when stderr is not a terminal.
source "$(dirname "$0")/lib/checks.bash"

printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Wrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.033\n0 0 0\n' >"$tmp/bad_channel.bvh"
head -c 2000 "$walk" >"$tmp/truncated.bvh"
printf 'not a glb at all' >"$tmp/garbage.glb"
printf '{"asset": {"version": "2.0"}, "nodes": [{"name": "a"}]}\n' >"$tmp/still.gltf"

# expect NAME PATTERN OUTPUT ARGS... : exit 2, exactly one stderr line matching PATTERN, OUTPUT absent.
expect() {
  local name="$1" pattern="$2" out="$3"
  shift 3
  rm -f "$out"
  "$cli" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" != 2 ]; then
    echo "FAIL $name: exit code $rc, expected 2:"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif [ "$(wc -l <"$tmp/stderr")" != 1 ]; then
    echo "FAIL $name: $(wc -l <"$tmp/stderr") lines on stderr, expected 1:"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif ! grep -Eq -- "$pattern" "$tmp/stderr"; then
    echo "FAIL $name: stderr does not match '$pattern':"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif [ -e "$out" ]; then
    echo "FAIL $name: output file left behind"; failures=$((failures + 1))
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}

o="$tmp/o.gif"
b="$tmp/o.bvh"
expect missing       "missing\.bvh: cannot open"                     "$o" clip "$tmp/missing.bvh" --gif "$o"
expect bad_channel   "bad_channel\.bvh:5:[0-9]+: .*Wrotation"        "$o" clip "$tmp/bad_channel.bvh" --gif "$o"
expect truncated     "truncated\.bvh:[0-9]+:[0-9]+: "                "$o" clip "$tmp/truncated.bvh" --gif "$o"
expect garbage_glb   "garbage\.glb:1:1: expected a value"            "$o" clip "$tmp/garbage.glb" --gif "$o"
expect no_animation  "still\.gltf: the file has no animation"        "$o" clip "$tmp/still.gltf" --gif "$o"
expect extension     "walk\.txt: expected a \.bvh, \.gltf or \.glb"  "$o" clip "$tmp/walk.txt" --gif "$o"
expect no_gif        "--gif OUT\.gif is required"                    "$o" clip "$walk"
expect gif_dir       "does not exist"                                "$tmp/no/o.gif" clip "$walk" --gif "$tmp/no/o.gif"
expect exaggerate    "--exaggerate big: expected a number"           "$o" clip "$walk" --gif "$o" --exaggerate big
expect mode          "--mode cubist: expected paper or detail"       "$o" clip "$walk" --gif "$o" --mode cubist
expect time_shift    "--time-shift 3: expected a number from -0\.9 to 0\.9" "$o" clip "$walk" --gif "$o" --time-shift 3
expect clip_on_bvh   "--clip names a glTF animation"                 "$o" clip "$walk" --gif "$o" --clip Walk
expect option        "clip: unknown option --exagerate"              "$o" clip "$walk" --gif "$o" --exagerate 3
expect feet          "--feet-together 2: expected a number from 0 to 1" "$o" clip "$walk" --gif "$o" --feet-together 2
expect bake_no_out   "bake: -o OUT\.bvh is required"                 "$b" bake "$walk"
expect bake_glb      "garbage\.glb: bake reads a \.bvh file"         "$b" bake "$tmp/garbage.glb" -o "$b"
expect bake_bad      "bad_channel\.bvh:5:[0-9]+: "                   "$b" bake "$tmp/bad_channel.bvh" -o "$b"
expect bake_ext      "o\.txt: the output file must end in \.bvh"     "$tmp/o.txt" bake "$walk" -o "$tmp/o.txt"
fox="$src/../shared/data/gltf/Fox.glb"
if [ -f "$fox" ]; then
  expect no_such_clip "--clip Dance: .* has no such animation \(it has: Survey, Walk, Run\)" "$o" clip "$fox" --gif "$o" --clip Dance
fi

# Good clips: a GIF (original | amplified), a bake that reads back, no progress bar off a tty.
if "$cli" clip "$walk" --gif "$tmp/walk.gif" --size 160x80 --exaggerate 20 --foot-lock --time-shift 0.3 \
     >/dev/null 2>"$tmp/stderr" && [ -s "$tmp/walk.gif" ] && [ ! -s "$tmp/stderr" ]; then
  echo "ok   walk renders to a GIF"
else
  echo "FAIL walk GIF: $(cat "$tmp/stderr")"; failures=$((failures + 1))
fi
if "$cli" bake "$walk" -o "$tmp/baked.bvh" --exaggerate 20 --cartoon-filter 0.5 --foot-lock >/dev/null 2>"$tmp/stderr" &&
   [ ! -s "$tmp/stderr" ] && grep -q '^MOTION' "$tmp/baked.bvh" &&
   "$cli" clip "$tmp/baked.bvh" --out "$tmp/baked.png" --size 120x60 >/dev/null 2>&1 && [ -s "$tmp/baked.png" ]; then
  echo "ok   bake writes a BVH that reads back"
else
  echo "FAIL bake: $(cat "$tmp/stderr")"; failures=$((failures + 1))
fi
if [ "$(grep -c '' "$tmp/baked.bvh")" -gt 100 ] && cmp -s <("$cli" bake "$walk" -o "$tmp/again.bvh" --exaggerate 20 --cartoon-filter 0.5 --foot-lock >/dev/null && cat "$tmp/again.bvh") "$tmp/baked.bvh"; then
  echo "ok   bake is deterministic"
else
  echo "FAIL bake differs between runs"; failures=$((failures + 1))
fi
jump="$src/assets/clips/jump.bvh"
if "$cli" bake "$jump" -o "$tmp/jump_plain.bvh" --exaggerate 30 >/dev/null 2>&1 &&
   "$cli" bake "$jump" -o "$tmp/jump_high.bvh" --exaggerate 30 --jump >/dev/null 2>&1 &&
   ! cmp -s "$tmp/jump_plain.bvh" "$tmp/jump_high.bvh"; then
  echo "ok   --jump changes the bake"
else
  echo "FAIL --jump: the bake is the same with and without it"; failures=$((failures + 1))
fi
if [ -f "$fox" ]; then
  if "$cli" clip "$fox" --clip Run --out "$tmp/fox.png" --size 200x100 --mode paper >/dev/null 2>"$tmp/stderr" && [ -s "$tmp/fox.png" ]; then
    echo "ok   Fox.glb's Run renders"
  else
    echo "FAIL Fox: $(cat "$tmp/stderr")"; failures=$((failures + 1))
  fi
fi
# Morph targets: the box's clip (tests/fixtures/gltf/morph_box.gltf, written by skin_test.cpp's
# morphing_box_gltf) takes its blend shape from weight 0 to 1 and is posed alike at both ends,
# so its first and last frames differ by the morph alone.
box="$src/tests/fixtures/gltf/morph_box.gltf"
if "$cli" clip "$box" --out "$tmp/box0.png" --phase 0 --size 160x80 >/dev/null 2>"$tmp/stderr" &&
   "$cli" clip "$box" --out "$tmp/box1.png" --phase 1 --size 160x80 >/dev/null 2>>"$tmp/stderr" &&
   [ -s "$tmp/box0.png" ] && [ ! -s "$tmp/stderr" ] && ! cmp -s "$tmp/box0.png" "$tmp/box1.png"; then
  echo "ok   a glTF's animated morph targets are drawn"
else
  echo "FAIL morph targets: the first and last frames are the same: $(cat "$tmp/stderr")"; failures=$((failures + 1))
fi
# On a terminal (script(1) gives one) the bake shows a progress bar, ended before the result.
if command -v script >/dev/null; then
  TOONAMP_PROGRESS=1 script -qec "'$cli' bake '$walk' -o '$tmp/tty.bvh'" /dev/null >"$tmp/tty.out" 2>&1
  if grep -q 'baking \[=*\] 100%' "$tmp/tty.out" && tr -d '\r' <"$tmp/tty.out" | grep -qx "$tmp/tty.bvh"; then
    echo "ok   progress bar on a terminal"
  else
    echo "FAIL progress bar:"; cat -A "$tmp/tty.out"; failures=$((failures + 1))
  fi
fi
if ls -a "$tmp" | grep -q 'tmp-'; then echo "FAIL temporary file left behind"; failures=$((failures + 1)); fi

[ "$failures" = 0 ] && echo "all clip checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
