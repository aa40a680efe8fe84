#!/usr/bin/env python3
"""Prints a GIF's width, height and frame count (image descriptors), walking its blocks.

usage: gif_frames.py FILE.gif      exit 0, or 2 for a file that is not a whole GIF
"""
import struct
import sys


def frames(data):
    if data[:6] not in (b"GIF87a", b"GIF89a"):
        raise ValueError("not a GIF")
    width, height, flags = struct.unpack("<HHB", data[6:11])
    pos = 13
    if flags & 0x80:
        pos += 3 << ((flags & 7) + 1)

    def skip_sub_blocks(p):
        while data[p] != 0:
            p += data[p] + 1
        return p + 1

    count = 0
    while True:
        kind = data[pos]
        if kind == 0x3B:  # trailer
            return width, height, count
        if kind == 0x21:  # extension: label, then sub-blocks
            pos = skip_sub_blocks(pos + 2)
        elif kind == 0x2C:  # image: descriptor, local colour table, LZW size, sub-blocks
            local = data[pos + 9]
            pos += 10
            if local & 0x80:
                pos += 3 << ((local & 7) + 1)
            pos = skip_sub_blocks(pos + 1)
            count += 1
        else:
            raise ValueError(f"unexpected block 0x{kind:02x} at byte {pos}")


def main(argv):
    try:
        with open(argv[1], "rb") as f:
            w, h, n = frames(f.read())
    except (IndexError, ValueError, OSError) as e:
        print(f"gif_frames.py: {e}", file=sys.stderr)
        return 2
    print(w, h, n)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
