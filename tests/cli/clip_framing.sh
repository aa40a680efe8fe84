#!/usr/bin/env bash
# `toonamp clip` frames the figure well: on every shared mocap clip and on the Fox and CesiumMan
# glTF files, in frames spread over the clip, the figure (in both panels) spans at least 60 % of
# the panel's height and never touches its edges (nothing cut off). Measured in the rendered PNGs
# (figure_extent.py). Skips without the shared data.
source "$(dirname "$0")/lib/checks.bash"
here="$(dirname "$0")"
data="$src/../shared/data"
if [ ! -d "$data/mocap" ] || [ ! -d "$data/gltf" ]; then
  echo "skipped: the shared data ($data) is absent"
  exit 0
fi

phases="0 0.2 0.4 0.6 0.8 1"
for clip in "$data"/mocap/*.bvh "$data/gltf/Fox.glb" "$data/gltf/CesiumMan.glb"; do
  name="$(basename "$clip")"
  pngs=()
  for p in $phases; do
    out="$tmp/${name%.*}_$p.png"
    if ! "$cli" clip "$clip" --out "$out" --phase "$p" --size 320x180 --exaggerate 15 >/dev/null 2>"$tmp/stderr"; then
      fail "$name at $p: $(cat "$tmp/stderr")"
      continue
    fi
    pngs+=("$out")
  done
  [ "${#pngs[@]}" = 0 ] && continue
  python3 "$here/figure_extent.py" "${pngs[@]}" >"$tmp/extent"
  # Per panel: the figure's span over the frames (top of the highest, bottom of the lowest), the
  # smallest span in one frame, and any frame where it is cut off.
  verdict=$(awk '
    { s = $2; ph[s] = $7
      if ($3 < 0) { empty = 1; next }
      if (!(s in top) || $3 + 0 < top[s]) top[s] = $3 + 0
      if (!(s in bottom) || $4 + 0 > bottom[s]) bottom[s] = $4 + 0
      if (!(s in least) || $5 + 0 < least[s]) least[s] = $5 + 0
      if ($6 == 1) cut = cut " " s "@" $1 }
    END {
      bad = empty ? " no figure in a frame" : ""
      for (s in top) {
        f = (bottom[s] - top[s] + 1) / ph[s]
        line = line sprintf(" %s %.2f (one frame at least %.2f)", s, f, least[s])
        if (f < 0.6) bad = bad sprintf(" %s spans %.2f < 0.60", s, f)
      }
      if (cut != "") bad = bad " cut off:" cut
      print (bad == "" ? "ok" : "bad") "|" line "|" bad }' "$tmp/extent")
  if [ "${verdict%%|*}" = ok ]; then
    echo "ok   $name:$(echo "$verdict" | cut -d'|' -f2)"
  else
    fail "$name:$(echo "$verdict" | cut -d'|' -f2):$(echo "$verdict" | cut -d'|' -f3)"
  fi
done

[ "$failures" = 0 ] && echo "all framing checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
