#!/usr/bin/env bash
# `toonamp clip` and `toonamp bake` with spring chains (--springs) and bone squash
# (--bone-squash): they change what is drawn and baked, their numbers change it again, the same
# command gives the same bytes, a joint the skeleton lacks is bad input (exit 2, one line naming
# it and the close names, no output left), and --help lists every option with its range.
source "$(dirname "$0")/lib/checks.bash"

# differ NAME A B : the two files differ.
differ() {
  if cmp -s "$2" "$3"; then fail "$1: the output is the same"; else echo "ok   $1"; fi
}

o="$tmp/o.gif"
b="$tmp/o.bvh"
# Bad joints: named, with the close names listed.
expect unknown_spring   "--springs: no joint named 'LeftArn' \(close names: LeftArm" "$o" clip "$walk" --gif "$o" --springs Neck,LeftArn
expect unknown_squash   "--bone-squash: no joint named 'Spien' \(close names: Spine"  "$o" clip "$walk" --gif "$o" --bone-squash Spien
expect unknown_tip      "--springs: LeftArm:Hand: no joint named 'Hand' \(close names: .*LeftHand" "$o" clip "$walk" --gif "$o" --springs LeftArm:Hand
expect nothing_close    "no joint named 'Tail' \(none is close; the joints are Hips, "  "$o" clip "$walk" --gif "$o" --springs Tail
expect bake_unknown     "--springs: no joint named 'Nek' \(close names: Neck"         "$b" bake "$walk" -o "$b" --springs Nek
expect root_spring      "--springs: 'Hips' is the root"                             "$o" clip "$walk" --gif "$o" --springs Hips
expect tip_not_below    "--springs: Neck:LeftHand: 'LeftHand' is not below 'Neck'"  "$o" clip "$walk" --gif "$o" --springs Neck:LeftHand
expect overlap          "--springs: the chain from 'LeftForeArm' overlaps another chain at 'LeftForeArm'" "$o" clip "$walk" --gif "$o" --springs LeftArm,LeftForeArm
expect empty_name       "--springs Neck,,Head: expected joint names separated by commas" "$o" clip "$walk" --gif "$o" --springs Neck,,Head
expect squash_tip       "--bone-squash Spine:Chest: a joint name, without :TIP"     "$o" clip "$walk" --gif "$o" --bone-squash Spine:Chest
expect stiffness_range  "--spring-stiffness 9: expected a number from 0\.1 to 8"    "$o" clip "$walk" --gif "$o" --springs Neck --spring-stiffness 9
expect damping_range    "--spring-damping -1: expected a number from 0 to 2"        "$o" clip "$walk" --gif "$o" --springs Neck --spring-damping -1
expect strength_range   "--squash-strength 3: expected a number from 0 to 1"        "$o" clip "$walk" --gif "$o" --bone-squash Spine --squash-strength 3
expect springs_value    "--springs needs a value"                                   "$o" clip "$walk" --gif "$o" --springs

# The options change the GIF (the amplified half), and their numbers change it again.
common=(--size 160x80 --exaggerate 20)
run plain "$tmp/plain.gif" clip "$walk" --gif "$tmp/plain.gif" "${common[@]}" &&
  run springs "$tmp/springs.gif" clip "$walk" --gif "$tmp/springs.gif" "${common[@]}" --springs LeftArm,RightArm,Neck &&
  differ "--springs changes the GIF" "$tmp/plain.gif" "$tmp/springs.gif"
run stiff "$tmp/stiff.gif" clip "$walk" --gif "$tmp/stiff.gif" "${common[@]}" --springs LeftArm,RightArm,Neck \
    --spring-stiffness 7 --spring-damping 1.5 &&
  differ "--spring-stiffness and --spring-damping change the GIF" "$tmp/springs.gif" "$tmp/stiff.gif"
run squash "$tmp/squash.gif" clip "$walk" --gif "$tmp/squash.gif" "${common[@]}" --bone-squash Spine,LeftUpLeg,RightUpLeg --squash-strength 0.5 &&
  differ "--bone-squash changes the GIF" "$tmp/plain.gif" "$tmp/squash.gif"
run again "$tmp/again.gif" clip "$walk" --gif "$tmp/again.gif" "${common[@]}" --springs LeftArm,RightArm,Neck &&
  if cmp -s "$tmp/springs.gif" "$tmp/again.gif"; then echo "ok   the same command gives the same GIF"; else fail "the GIF differs between runs"; fi
# One frame (--out) is that frame of the loop, springs and all.
run frame "$tmp/frame.png" clip "$walk" --out "$tmp/frame.png" --phase 0.5 "${common[@]}" --springs LeftArm,RightArm,Neck &&
  run plain_frame "$tmp/plain.png" clip "$walk" --out "$tmp/plain.png" --phase 0.5 "${common[@]}" &&
  differ "--springs changes a frame" "$tmp/plain.png" "$tmp/frame.png"

# The bake: springs turn the chains' joints (the BVH differs), and the same bake twice is the same.
run bake_plain "$tmp/plain.bvh" bake "$walk" -o "$tmp/plain.bvh" --exaggerate 20 &&
  run bake_springs "$tmp/springs.bvh" bake "$walk" -o "$tmp/springs.bvh" --exaggerate 20 --springs LeftArm,RightArm,Neck:Head &&
  differ "--springs changes the bake" "$tmp/plain.bvh" "$tmp/springs.bvh"
run bake_again "$tmp/again.bvh" bake "$walk" -o "$tmp/again.bvh" --exaggerate 20 --springs LeftArm,RightArm,Neck:Head &&
  if cmp -s "$tmp/springs.bvh" "$tmp/again.bvh"; then echo "ok   the same bake twice is the same"; else fail "the bake differs between runs"; fi
# The plain parts of a bake with springs are the plain bake's: the root's six channels agree to
# 1e-3 (the Character's clock sums float frames), while the springs' joints turn.
if [ -s "$tmp/springs.bvh" ] && [ -s "$tmp/plain.bvh" ] &&
   [ "$(grep -c '' "$tmp/springs.bvh")" = "$(grep -c '' "$tmp/plain.bvh")" ] &&
   paste -d' ' <(sed -n '/^MOTION/,$p' "$tmp/plain.bvh" | awk 'NR > 3') <(sed -n '/^MOTION/,$p' "$tmp/springs.bvh" | awk 'NR > 3') |
     awk '{ n = NF / 2; for (i = 1; i <= n; ++i) { d = $i - $(i + n); if (d < 0) d = -d; if (i <= 6 && d > root) root = d; if (d > all) all = d } }
          END { printf "  root channels differ by %g at most, all by %g\n", root, all; exit !(root < 1e-3 && all > 1) }'; then
  echo "ok   the springs leave the root's motion as it was"
else
  fail "the bake with springs moved the root, or turned nothing"
fi
# A BVH keeps no scales: the bake says which squash it leaves out.
"$cli" bake "$walk" -o "$tmp/squash.bvh" --bone-squash Spine >/dev/null 2>"$tmp/stderr"
if [ $? = 0 ] && grep -q "note: --bone-squash: a BVH has no scale channels; the bake leaves out the squash of Spine" "$tmp/stderr"; then
  echo "ok   bake notes the squash it cannot keep"
else
  fail "bake --bone-squash note: $(cat "$tmp/stderr")"
fi

# A glTF character: springs on the fox's tail.
fox="$src/../shared/data/gltf/Fox.glb"
if [ -f "$fox" ]; then
  run fox_plain "$tmp/fox.png" clip "$fox" --clip Run --out "$tmp/fox.png" --phase 0.3 --size 200x100 &&
    run fox_tail "$tmp/fox_tail.png" clip "$fox" --clip Run --out "$tmp/fox_tail.png" --phase 0.3 --size 200x100 \
        --springs b_Tail01_012 --spring-stiffness 1.5 &&
    differ "springs on Fox's tail change its frame" "$tmp/fox.png" "$tmp/fox_tail.png"
fi

# --help lists the options with their ranges.
help="$("$cli" --help)"
for line in "--springs JOINTS" "--spring-stiffness HZ .*0\.1 to 8 Hz" "--spring-damping R .*0 to 2" "--bone-squash JOINTS" \
            "--squash-strength S .*0 to 1" "NAME:TIP" "close names"; do
  if grep -Eq -- "$line" <<<"$help"; then echo "ok   --help: $line"; else fail "--help does not list '$line'"; fi
done
if ls -a "$tmp" | grep -q 'tmp-'; then fail "temporary file left behind"; fi

[ "$failures" = 0 ] && echo "all spring checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
