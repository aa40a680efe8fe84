#!/usr/bin/env bash
# `toonamp bake` and its input file: a bake onto its own input (by the same path, another spelling
# of it, a symbolic or a hard link) is refused with exit 2 and one line, the input untouched; a
# BVH with more data rows than its Frames line is read whole, with one warning naming the line;
# fewer rows or a cut row stay an error naming the line.
source "$(dirname "$0")/lib/checks.bash"

mkdir "$tmp/dir"
cp "$src/assets/clips/walk.bvh" "$tmp/dir/in.bvh"
sum="$(cksum <"$tmp/dir/in.bvh")"
ln -s "$tmp/dir/in.bvh" "$tmp/link.bvh"
ln "$tmp/dir/in.bvh" "$tmp/hard.bvh"

refused() {  # NAME OUT: bake dir/in.bvh -o OUT is refused
  local name="$1" out="$2"
  "$cli" bake "$tmp/dir/in.bvh" -o "$out" --exaggerate 30 >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" != 2 ]; then
    fail "$name: exit code $rc, expected 2: $(cat "$tmp/stderr")"
  elif [ "$(wc -l <"$tmp/stderr")" != 1 ] || ! grep -q "will not overwrite its input" "$tmp/stderr"; then
    fail "$name: stderr: $(cat "$tmp/stderr")"
  elif [ "$(cksum <"$tmp/dir/in.bvh")" != "$sum" ]; then
    fail "$name: the input changed"
  elif ls -a "$tmp" "$tmp/dir" | grep -q 'tmp-'; then
    fail "$name: a temporary file was left"
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}
refused same_path "$tmp/dir/in.bvh"
refused dotted_path "$tmp/dir/../dir/./in.bvh"
refused double_slash "$tmp//dir//in.bvh"
refused symbolic_link "$tmp/link.bvh"
refused hard_link "$tmp/hard.bvh"
(cd "$tmp/dir" && "$cli" bake in.bvh -o ./in.bvh >/dev/null 2>"$tmp/stderr"; [ $? = 2 ]) &&
  echo "ok   relative paths: refused" || fail "relative in.bvh -o ./in.bvh: not refused"
# The same name in another folder is another file.
mkdir "$tmp/other"
if "$cli" bake "$tmp/dir/in.bvh" -o "$tmp/other/in.bvh" >/dev/null 2>"$tmp/stderr" && [ -s "$tmp/other/in.bvh" ]; then
  echo "ok   the same name elsewhere is written"
else
  fail "bake to other/in.bvh: $(cat "$tmp/stderr")"
fi

# More rows than Frames says: all read, one warning "file:line: warning: ...", the bake has them all.
frames_line=$(grep -n '^Frames' "$tmp/dir/in.bvh" | cut -d: -f1)
rows=$(grep -c '' "$tmp/dir/in.bvh")
count=$(sed -n "${frames_line}s/Frames: *//p" "$tmp/dir/in.bvh" | tr -d '\r')
sed "${frames_line}s/.*/Frames: $((count - 1))/" "$tmp/dir/in.bvh" >"$tmp/extra.bvh"
if "$cli" bake "$tmp/extra.bvh" -o "$tmp/extra_out.bvh" >/dev/null 2>"$tmp/stderr" &&
   [ "$(wc -l <"$tmp/stderr")" = 1 ] &&
   grep -q "^toonamp: $tmp/extra.bvh:$rows: warning: 1 more data row than 'Frames: $((count - 1))' on line $frames_line says" "$tmp/stderr" &&
   grep -q "^Frames: $count$" "$tmp/extra_out.bvh"; then
  echo "ok   one row more: read, $(cat "$tmp/stderr")"
else
  fail "one row more: $(cat "$tmp/stderr")"
fi
# Fewer rows than it says, and the last row cut: an error naming the line, nothing written.
sed "${frames_line}s/.*/Frames: $((count + 1))/" "$tmp/dir/in.bvh" >"$tmp/fewer.bvh"
"$cli" bake "$tmp/fewer.bvh" -o "$tmp/fewer_out.bvh" >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" = 2 ] && grep -q "fewer\.bvh:$((rows + 1)):[0-9]*: the file ends after $count frames of $((count + 1))" "$tmp/stderr" &&
   [ ! -e "$tmp/fewer_out.bvh" ]; then
  echo "ok   one row fewer: $(cat "$tmp/stderr")"
else
  fail "one row fewer: exit $rc: $(cat "$tmp/stderr")"
fi
{ cat "$tmp/extra.bvh"; echo "0 1 2"; } >"$tmp/cut.bvh"
"$cli" bake "$tmp/cut.bvh" -o "$tmp/cut_out.bvh" >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" = 2 ] && grep -q "cut\.bvh:$((rows + 1)):[0-9]*: .*too few channels" "$tmp/stderr" && [ ! -e "$tmp/cut_out.bvh" ]; then
  echo "ok   a cut row past the count: $(cat "$tmp/stderr")"
else
  fail "a cut row past the count: exit $rc: $(cat "$tmp/stderr")"
fi

[ "$failures" = 0 ] && echo "all bake input checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
