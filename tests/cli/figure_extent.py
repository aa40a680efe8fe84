#!/usr/bin/env python3
"""Where the figure is in frames of `toonamp clip --out`: two panels, original and amplified,
side by side or one above the other, with a grey divider between them.

usage: figure_extent.py FRAME.png...

For each panel of each frame, prints one line:
  FILE PANEL top bottom fraction cut height
top and bottom are the panel's first and last rows with figure pixels (anything that is neither
the background, the colour of the panel's top right corner, nor the ground line: a row that is
mostly not background), fraction is (bottom - top + 1) / height (the panel's), and cut is 1 when
a figure pixel lies on the panel's outer rows or columns (the figure goes past the frame), else 0.
A panel with no figure prints top = bottom = -1. Pure Python (no PIL on the CI machine).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
from pngdiff import read_png  # noqa: E402

THRESHOLD = 40  # a channel this far from the background is drawn


def is_divider(px, channels, offsets):
    return all(px[o] == 150 and px[o + 1] == 150 and px[o + 2] == 150 for o in offsets)


def panels(path):
    """(side, x0, y0, x1, y1) of the two panels (inclusive), without the divider between them."""
    width, height, channels, px = read_png(path)
    half_w, half_h = width // 2, height // 2
    if is_divider(px, channels, [(y * width + half_w) * channels for y in range(height)]):
        boxes = [("original", 0, 0, half_w - 1, height - 1), ("amplified", half_w + 1, 0, width - 1, height - 1)]
    elif is_divider(px, channels, [(half_h * width + x) * channels for x in range(width)]):
        boxes = [("original", 0, 0, width - 1, half_h - 1), ("amplified", 0, half_h + 1, width - 1, height - 1)]
    else:
        raise ValueError(f"{path}: no divider between two panels")
    return width, channels, px, boxes


def measure(path):
    width, channels, px, boxes = panels(path)
    rows = []
    for side, x0, y0, x1, y1 in boxes:
        at = lambda x, y: (y * width + x) * channels  # noqa: E731
        bg = px[at(x1, y0):at(x1, y0) + 3]
        drawn_rows = []
        for y in range(y0, y1 + 1):
            drawn = []
            for x in range(x0, x1 + 1):
                p = at(x, y)
                if max(abs(px[p] - bg[0]), abs(px[p + 1] - bg[1]), abs(px[p + 2] - bg[2])) > THRESHOLD:
                    drawn.append(x)
            drawn_rows.append(drawn)
        span, height = x1 - x0 + 1, y1 - y0 + 1
        figure = [r for r in range(height) if drawn_rows[r] and len(drawn_rows[r]) <= 0.9 * span]
        if not figure:
            rows.append((side, -1, -1, 0.0, 0, height))
            continue
        top, bottom = figure[0], figure[-1]
        cut = top == 0 or bottom == height - 1 or any(
            drawn_rows[r][0] == x0 or drawn_rows[r][-1] == x1 for r in figure)
        rows.append((side, top, bottom, (bottom - top + 1) / height, 1 if cut else 0, height))
    return rows


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for path in argv[1:]:
        for side, top, bottom, fraction, cut, height in measure(path):
            print(f"{path} {side} {top} {bottom} {fraction:.3f} {cut} {height}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
