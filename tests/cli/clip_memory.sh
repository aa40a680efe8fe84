#!/usr/bin/env bash
# `toonamp clip --gif` streams its frames to the GIF encoder: a clip six times as long at the same
# size takes (almost) no more memory, where holding the frames would take 0.2 MiB more a frame,
# and its GIF has every frame. A size too large to draw is refused up front: exit 2, one line,
# no output.
source "$(dirname "$0")/lib/checks.bash"
here="$(dirname "$0")"

for size in 8192x4096 3841x100 100x2161; do
  for out in --gif:"$tmp/big.gif" --out:"$tmp/big.png"; do
    flag="${out%%:*}" file="${out#*:}"
    "$cli" clip "$walk" "$flag" "$file" --size "$size" >/dev/null 2>"$tmp/stderr"
    rc=$?
    if [ "$rc" = 2 ] && [ "$(wc -l <"$tmp/stderr")" = 1 ] &&
       grep -q "^toonamp: --size $size: a clip is at most 3840x2160" "$tmp/stderr" && [ ! -e "$file" ]; then
      echo "ok   $size $flag refused: $(cat "$tmp/stderr")"
    else
      fail "$size $flag: exit $rc: $(cat "$tmp/stderr")"
    fi
  done
done

# The walk (100 frames at 30 fps) and the same walk six times over (600 frames, 20 s).
frames_line=$(grep -n '^Frames' "$walk" | cut -d: -f1)
{
  head -n $((frames_line - 1)) "$walk"
  echo "Frames: 600"
  sed -n "$((frames_line + 1))p" "$walk"
  for i in 1 2 3 4 5 6; do tail -n +$((frames_line + 2)) "$walk"; done
} >"$tmp/long.bvh"

# peak_kib ARGS...: runs the CLI, prints its peak resident memory in KiB (getrusage of the child).
peak_kib() {
  python3 -c '
import resource, subprocess, sys
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
sys.stderr.write(r.stderr.decode())
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss if r.returncode == 0 else -1)' "$cli" "$@"
}
short_kib=$(peak_kib clip "$walk" --gif "$tmp/short.gif" --size 320x180)
long_kib=$(peak_kib clip "$tmp/long.bvh" --gif "$tmp/long.gif" --size 320x180)
read -r w h n <<<"$(python3 "$here/gif_frames.py" "$tmp/long.gif")"
# One loop at 25 frames a second: 599 frames of 1/30 s are 19.97 s, so 500 frames.
if [ "$w" = 320 ] && [ "$h" = 180 ] && [ "$n" = 500 ]; then
  echo "ok   the long clip's GIF: ${w}x${h}, $n frames"
else
  fail "the long clip's GIF: ${w}x${h}, $n frames, expected 320x180 and 500"
fi
# Holding 500 frames of 320x180 would be 110 MiB more than 84 frames; streaming, a few MiB.
if [ "$short_kib" -gt 0 ] && [ "$long_kib" -gt 0 ] && [ $((long_kib - short_kib)) -lt 16384 ]; then
  echo "ok   peak memory: $((short_kib / 1024)) MiB for 84 frames, $((long_kib / 1024)) MiB for 500"
else
  fail "peak memory: $short_kib KiB for 84 frames, $long_kib KiB for 500 (more than 16 MiB apart)"
fi
if ls -a "$tmp" | grep -q 'tmp-'; then fail "a temporary file was left"; fi

[ "$failures" = 0 ] && echo "all clip memory checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
