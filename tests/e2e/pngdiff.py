#!/usr/bin/env python3
"""Compares two 8-bit RGB/RGBA PNGs (what render::write_png writes) with a tolerance.

usage: pngdiff.py ACTUAL.png GOLDEN.png [--channel N] [--fraction F] [--diff OUT.ppm]

A pixel differs when any channel differs by more than N (default 40); the images match when at
most a fraction F (default 0.005) of the pixels differ. Exit 0 match, 1 mismatch, 2 bad input.
Pure Python (no PIL on the CI machine): a PNG reader for non-interlaced 8-bit colour images.
"""
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, width = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace != 0:
                raise ValueError(f"{path}: only 8-bit non-interlaced RGB/RGBA PNGs are supported")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if width is None:
        raise ValueError(f"{path}: no IHDR chunk")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    out = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if ftype == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 255
        elif ftype == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif ftype == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif ftype == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = prev[i]
                c = prev[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        elif ftype != 0:
            raise ValueError(f"{path}: bad filter type {ftype} on row {y}")
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return width, height, channels, out


def main(argv):
    args = argv[1:]
    channel, fraction, diff_path = 40, 0.005, None
    files = []
    i = 0
    while i < len(args):
        if args[i] == "--channel":
            channel = int(args[i + 1]); i += 2
        elif args[i] == "--fraction":
            fraction = float(args[i + 1]); i += 2
        elif args[i] == "--diff":
            diff_path = args[i + 1]; i += 2
        else:
            files.append(args[i]); i += 1
    if len(files) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        w1, h1, c1, a = read_png(files[0])
        w2, h2, c2, b = read_png(files[1])
    except (OSError, ValueError, zlib.error) as e:
        print(f"pngdiff: {e}", file=sys.stderr)
        return 2
    if (w1, h1) != (w2, h2):
        print(f"pngdiff: sizes differ: {files[0]} is {w1}x{h1}, {files[1]} is {w2}x{h2}")
        return 1
    differing, worst = 0, 0
    mask = bytearray(w1 * h1)
    for p in range(w1 * h1):
        d = max(abs(a[p * c1 + k] - b[p * c2 + k]) for k in range(3))
        if d > channel:
            differing += 1
            mask[p] = 255
        worst = max(worst, d)
    share = differing / float(w1 * h1)
    print(f"pngdiff: {differing} of {w1 * h1} pixels differ by more than {channel} ({share:.4%}; "
          f"limit {fraction:.4%}); largest channel difference {worst}")
    if diff_path:
        with open(diff_path, "wb") as f:
            f.write(b"P5\n%d %d\n255\n" % (w1, h1) + bytes(mask))
    return 0 if share <= fraction else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
