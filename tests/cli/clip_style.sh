#!/usr/bin/env bash
# The stylised walk in `toonamp bake` (and `clip`): --style REF --style-neutral NEUTRAL learns
# how REF differs from NEUTRAL and applies it, --style-amount scales it (0: the plain bake, byte
# for byte), `toonamp style` saves the table and --style-table applies it (the same bytes as the
# pair), and half a pair, a bad table, another skeleton or an amount out of range is bad input
# (exit 2, one line naming what, no output left). --help lists every style option with its range.
source "$(dirname "$0")/lib/checks.bash"

# The swagger: the walk with the spine's twist (column 9 of each frame, after
# the 6 root channels and its Z and X: Yrotation) swung twice as far about 0 and raised 4 degrees.
awk 'm && NF > 10 { $9 = 2 * $9 + 4 } { print } /^Frame Time/ { m = 1 }' "$walk" > "$tmp/swagger.bvh"
# The same two walks with a joint renamed: a style of another skeleton.
sed 's/JOINT Spine$/JOINT Spina/' "$walk" > "$tmp/other_neutral.bvh"
sed 's/JOINT Spine$/JOINT Spina/' "$tmp/swagger.bvh" > "$tmp/other_swagger.bvh"
printf '{"toonamp_style": 1,\n "joints": {"Spine": {"Zrotation": {"maximum": 2}}}}\n' > "$tmp/bad.json"

b="$tmp/o.bvh"
expect half_pair        "--style .*swagger\.bvh needs --style-neutral"        "$b" bake "$walk" -o "$b" --style "$tmp/swagger.bvh"
expect other_half       "--style-neutral .*walk\.bvh needs --style REF\.bvh"  "$b" bake "$walk" -o "$b" --style-neutral "$walk"
expect both_sources     "--style-table and --style both give a style"         "$b" bake "$walk" -o "$b" --style "$tmp/swagger.bvh" --style-neutral "$walk" --style-table "$tmp/bad.json"
expect amount_alone     "--style-amount does nothing without --style"         "$b" bake "$walk" -o "$b" --style-amount 0.5
expect amount_range     "--style-amount 4: expected a number from -3 to 3"   "$b" bake "$walk" -o "$b" --style "$tmp/swagger.bvh" --style-neutral "$walk" --style-amount 4
expect not_bvh          "--style .*bad\.json: expected a \.bvh walk"          "$b" bake "$walk" -o "$b" --style "$tmp/bad.json" --style-neutral "$walk"
expect bad_table        "bad\.json:2:36: joint 'Spine' channel Zrotation is missing the field 'minimum'" "$b" bake "$walk" -o "$b" --style-table "$tmp/bad.json"
expect other_skeleton   "learned on a skeleton of another shape: it has joint 'Spina'" "$b" bake "$walk" -o "$b" --style "$tmp/other_swagger.bvh" --style-neutral "$tmp/other_neutral.bvh"
expect missing_ref      "nope\.bvh: cannot open file"                        "$b" bake "$walk" -o "$b" --style "$tmp/nope.bvh" --style-neutral "$walk"
expect style_no_out     "style: -o TABLE\.json is required"                   "$tmp/t.json" style "$tmp/swagger.bvh" "$walk"
expect style_half       "style: usage: style REF\.bvh NEUTRAL\.bvh -o TABLE\.json" "$tmp/t.json" style "$tmp/swagger.bvh" -o "$tmp/t.json"

common=(--exaggerate 10)
if run plain "$tmp/plain.bvh" bake "$walk" -o "$tmp/plain.bvh" "${common[@]}" &&
   run styled "$tmp/styled.bvh" bake "$walk" -o "$tmp/styled.bvh" "${common[@]}" --style "$tmp/swagger.bvh" --style-neutral "$walk" &&
   run zero "$tmp/zero.bvh" bake "$walk" -o "$tmp/zero.bvh" "${common[@]}" --style "$tmp/swagger.bvh" --style-neutral "$walk" --style-amount 0 &&
   run half "$tmp/half.bvh" bake "$walk" -o "$tmp/half.bvh" "${common[@]}" --style "$tmp/swagger.bvh" --style-neutral "$walk" --style-amount 0.5; then
  if cmp -s "$tmp/plain.bvh" "$tmp/styled.bvh"; then fail "--style did not change the bake"; else echo "ok   --style changes the bake"; fi
  if cmp -s "$tmp/plain.bvh" "$tmp/zero.bvh"; then echo "ok   --style-amount 0 is the plain bake, byte for byte"; else fail "--style-amount 0 changed the bake"; fi
  if cmp -s "$tmp/half.bvh" "$tmp/styled.bvh"; then fail "--style-amount 0.5 is the whole style"; else echo "ok   --style-amount 0.5 differs from 1"; fi
  # The spine's twist (column 9): its swing (largest - smallest) grows with the amount, as
  # the swagger's is wider than the walk's.
  swing() { awk 'm && NF > 10 { if (!n++ || $9 > hi) hi = $9; if (n == 1 || $9 < lo) lo = $9 } /^Frame Time/ { m = 1 } END { printf "%.3f", hi - lo }' "$1"; }
  echo "     spine twist's swing: walk $(swing "$walk"), swagger $(swing "$tmp/swagger.bvh"); baked at C = 10: plain $(swing "$tmp/plain.bvh"), half $(swing "$tmp/half.bvh"), styled $(swing "$tmp/styled.bvh")"
  if awk -v p="$(swing "$tmp/plain.bvh")" -v h="$(swing "$tmp/half.bvh")" -v s="$(swing "$tmp/styled.bvh")" 'BEGIN { exit !(p < h && h < s) }'; then
    echo "ok   the spine swings further with the amount"
  else
    fail "the spine's swing does not grow with the amount"
  fi
  # The table: saved, then applied, gives the same bake as the pair.
  if run save "$tmp/table.json" style "$tmp/swagger.bvh" "$walk" -o "$tmp/table.json" &&
     run table "$tmp/table.bvh" bake "$walk" -o "$tmp/table.bvh" "${common[@]}" --style-table "$tmp/table.json"; then
    if grep -q '"Spine"' "$tmp/table.json" && grep -q '"maximum"' "$tmp/table.json"; then echo "ok   the table names joints and shifts"; else fail "the table: $(head -c 300 "$tmp/table.json")"; fi
    if cmp -s "$tmp/table.bvh" "$tmp/styled.bvh"; then echo "ok   --style-table gives the pair's bake"; else fail "--style-table differs from the pair"; fi
  fi
fi

help="$("$cli" --help)"
for option in "--style REF.bvh" "--style-neutral" "--style-table" "--style-amount A .*-3 to 3" "style REF.bvh NEUTRAL.bvh -o TABLE.json"; do
  if printf '%s\n' "$help" | grep -Eq -- "$option"; then echo "ok   --help lists $option"; else fail "--help does not list $option"; fi
done

[ "$failures" = 0 ] && echo "all passed" || echo "$failures failed"
[ "$failures" = 0 ]
