#!/usr/bin/env python3
"""Checks that two screenshots of the jelly game differ where the jelly moved.

usage: check_pictures.py BEFORE.png AFTER.png WIDTH HEIGHT X1 Y1 X2 Y2

Both files must be 8-bit PNGs of WIDTH x HEIGHT. (X1, Y1) is the jelly's centre in BEFORE and
(X2, Y2) in AFTER (from the run's --print lines). A pixel differs when a colour channel differs by
more than 40. Passes when at least 0.5 % of the picture differs and, in a 50 x 50 box around each
centre, at least half the pixels do (the jelly left the first place and arrived at the second).
Exit 0 pass, 1 fail, 2 bad input. Decodes the PNGs with tests/e2e/pngdiff.py (pure Python).
"""
import os
import sys
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "e2e"))
from pngdiff import read_png  # noqa: E402

CHANNEL, PICTURE_SHARE, BOX_HALF, BOX_SHARE = 40, 0.005, 25, 0.5


def main(argv):
    if len(argv) != 9:
        print(__doc__, file=sys.stderr)
        return 2
    before, after = argv[1], argv[2]
    width, height = int(argv[3]), int(argv[4])
    centres = [(float(argv[5]), float(argv[6])), (float(argv[7]), float(argv[8]))]
    pictures = []
    for path in (before, after):
        try:
            w, h, channels, pixels = read_png(path)
        except (OSError, ValueError, zlib.error) as e:
            print(f"check_pictures: {e}")
            return 2
        if (w, h) != (width, height):
            print(f"check_pictures: {path} is {w}x{h}, expected {width}x{height}")
            return 1
        pictures.append((channels, pixels))
    (ca, a), (cb, b) = pictures
    differs = bytearray(width * height)
    for p in range(width * height):
        if max(abs(a[p * ca + k] - b[p * cb + k]) for k in range(3)) > CHANNEL:
            differs[p] = 1
    total = sum(differs)
    share = total / float(width * height)
    print(f"check_pictures: {total} of {width * height} pixels differ ({share:.2%}; at least {PICTURE_SHARE:.2%} needed)")
    failed = share < PICTURE_SHARE
    for name, (cx, cy) in zip(("before", "after"), centres):
        x0, x1 = max(int(cx) - BOX_HALF, 0), min(int(cx) + BOX_HALF, width)
        y0, y1 = max(int(cy) - BOX_HALF, 0), min(int(cy) + BOX_HALF, height)
        inside = sum(differs[y * width + x] for y in range(y0, y1) for x in range(x0, x1))
        box = max((x1 - x0) * (y1 - y0), 1)
        print(f"check_pictures: around the jelly {name} ({cx:.0f}, {cy:.0f}): {inside} of {box} pixels differ")
        if inside < BOX_SHARE * box:
            print(f"FAIL: the picture hardly changed where the jelly was {name} ({inside / box:.0%} < {BOX_SHARE:.0%})")
            failed = True
    if share < PICTURE_SHARE:
        print("FAIL: the two pictures are almost the same")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
