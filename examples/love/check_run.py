#!/usr/bin/env python3
"""Checks what a scripted run of the jelly game printed (love examples/love --frames N --print).

usage: check_run.py RUN.txt [--walker]

Each line "frame F x X y Y ratio R ground G trails T walker W style A D clip K" is one frame: the
jelly outline's centre, its width/height ratio (1 at rest: the jelly is as wide as it is tall),
whether it stands on something, how many staging trails it has, the passer-by's hips x, its
style's amount A and the most any of its joints is from its twin's without the style (D, px), and
the clip it plays (K: walk or hop); W, A, D and K are "-" when the game runs without it (no
libtoonamp_io). A landing is a frame whose ground flag goes from 0 to 1. The run passes when:
  - it has at least 3 landings, and within 15 frames of each the outline is squashed: the
    largest ratio is above 1.05 (wider than tall);
  - falling fast before a landing it is stretched (a ratio below 0.85 in the 10 frames before);
  - at rest (the first 30 frames, and the last 30 of a run that ends standing still) the ratio is
    within 0.02 of 1 and there are no trails;
  - some frames in flight have trails;
  - with --walker: the passer-by is there in every frame and walks on: 200 px or more to the
    right over the run, at most 3 px back in any frame (its trips back to the left edge, over
    500 px at once, aside);
  - the style does something: where its amount is above 0 the walker's joints are more than
    STYLE_SHOWS px from its twin's in at least 90 % of the frames; SETTLE frames after the amount
    goes to 0 they are within STYLE_GONE px (the springs, which swung with the style, have
    settled onto the same walk), when the run has such frames;
  - the hop (set_clip) plays once, from the scripted key at frame 60: the clip is "hop" for
    HOP_FRAMES frames (within 3), then "walk" again, and the walker goes on by 30 px or more
    while it hops (the jump leaps forward).
Prints one line per landing and a summary; exit 0 pass, 1 fail, 2 bad input.
"""
import re
import sys

LINE = re.compile(r"^frame (\d+) x (\S+) y (\S+) ratio (\S+) ground ([01]) trails (\d+) walker (\S+) "
                  r"style (\S+) (\S+) clip (\S+)$")
SQUASH, STRETCH, REST_TOLERANCE = 1.05, 0.85, 0.02
STYLE_SHOWS, STYLE_GONE, SETTLE = 2.0, 0.25, 90  # px, px, frames (1.5 s)
HOP_START, HOP_FRAMES = 60, 154     # the jump clip's 77 keys at 30 per second, at 60 frames per second


def check_style(frames):
    """The style's amount shows in the walker's pose, and its absence too (see the docstring)."""
    failures = []
    styled = [f for f in frames if f[7] > 0]
    shows = sum(1 for f in styled if f[8] > STYLE_SHOWS)
    print(f"the style (amount > 0) moved the walker more than {STYLE_SHOWS} px from its twin in {shows} of "
          f"{len(styled)} frames (up to {max([f[8] for f in styled] + [0]):.1f} px)")
    if not styled or shows < 0.9 * len(styled):
        failures.append(f"the style showed in only {shows} of {len(styled)} frames with an amount above 0")
    settled = [f for i, f in enumerate(frames) if i >= SETTLE and all(g[7] == 0 for g in frames[i - SETTLE:i + 1])]
    if settled:
        worst = max(f[8] for f in settled)
        print(f"{SETTLE} frames after the amount went to 0, the walker is within {worst:.3f} px of its twin "
              f"({len(settled)} frames)")
        if worst > STYLE_GONE:
            failures.append(f"at amount 0 the walker stays {worst:.3f} px from its twin (more than {STYLE_GONE})")
    return failures


def check_hop(frames):
    """The hop plays once, from frame HOP_START, for HOP_FRAMES frames, and carries the walker on."""
    hops = [f[0] for f in frames if f[9] == "hop"]
    if not hops:
        return ["the walker never hopped (no frame with clip hop)"]
    first, last = hops[0], hops[-1]
    by = {f[0]: f for f in frames}
    moved = by[last][6] - by[first][6]
    print(f"the walker hopped in frames {first} to {last} ({len(hops)} frames) and went on {moved:.1f} px")
    failures = []
    if first != HOP_START or len(hops) != last - first + 1 or abs(len(hops) - HOP_FRAMES) > 3:
        failures.append(f"the hop is frames {first}..{last} ({len(hops)} frames); expected {HOP_FRAMES} "
                        f"from frame {HOP_START}, in one go")
    if not moved >= 30:
        failures.append(f"the walker went on only {moved:.1f} px while it hopped (30 or more expected)")
    return failures


def main(argv):
    need_walker = "--walker" in argv[2:]
    argv = [a for a in argv if a != "--walker"]
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    frames = []
    with open(argv[1]) as f:
        for number, text in enumerate(f, 1):
            text = text.strip()
            if not text or text.startswith("#"):
                continue
            m = LINE.match(text)
            if not m:
                print(f"check_run: {argv[1]}:{number}: not a frame line: {text!r}")
                return 2
            frame, x, y, ratio, ground, trails, walker, amount, offset, clip = m.groups()
            there = walker != "-"
            frames.append((int(frame), float(x), float(y), float(ratio), ground == "1", int(trails),
                           float(walker) if there else None, float(amount) if there else None,
                           float(offset) if there else None, clip if there else None))
    if len(frames) < 120:
        print(f"check_run: only {len(frames)} frames; the check needs a run of 120 or more")
        return 2
    if [f[0] for f in frames] != list(range(1, len(frames) + 1)):
        print("check_run: frames are not numbered 1, 2, 3, ...")
        return 2

    failures = []
    landings = [i for i in range(1, len(frames)) if frames[i][4] and not frames[i - 1][4]]
    for i in landings:
        after = max(f[3] for f in frames[i:i + 15])
        before = min(f[3] for f in frames[max(i - 10, 0):i + 1])
        print(f"landing at frame {frames[i][0]}: stretched to {before:.3f} before, squashed to {after:.3f} after")
        if not after > SQUASH:
            failures.append(f"the landing at frame {frames[i][0]} is not squashed: largest ratio {after:.3f} <= {SQUASH}")
        if not before < STRETCH:
            failures.append(f"the fall before frame {frames[i][0]} is not stretched: smallest ratio {before:.3f} >= {STRETCH}")
    if len(landings) < 3:
        failures.append(f"{len(landings)} landings; the scripted run has at least 3")

    rests = [("the first 30 frames", frames[:30])]
    if all(f[4] for f in frames[-30:]) and not any(f[5] for f in frames[-30:]):
        rests.append(("the last 30 frames", frames[-30:]))
    for name, span in rests:
        worst = max(abs(f[3] - 1.0) for f in span)
        trails = max(f[5] for f in span)
        print(f"at rest in {name}: ratio within {worst:.4f} of 1, up to {trails} trails")
        if not worst <= REST_TOLERANCE:
            failures.append(f"at rest in {name} the ratio is off 1 by {worst:.4f} > {REST_TOLERANCE}")
        if trails:
            failures.append(f"at rest in {name} there are {trails} trails")
    flying_with_trails = sum(1 for f in frames if not f[4] and f[5] > 0)
    print(f"{flying_with_trails} frames in flight have trails")
    if flying_with_trails == 0:
        failures.append("no frame in flight has trails")

    if need_walker:
        if any(f[6] is None for f in frames):
            failures.append("the walker is missing (the game could not load libtoonamp_io or the clip: see its stderr)")
        else:
            steps = [b[6] - a[6] for a, b in zip(frames, frames[1:])]
            walked = sum(d for d in steps if abs(d) <= 500)
            back = min([d for d in steps if abs(d) <= 500] + [0.0])
            print(f"the walker walked {walked:.0f} px, its largest step back {abs(back):.2f} px, "
                  f"{sum(1 for d in steps if abs(d) > 500)} trips back to the left edge")
            if walked < 200:
                failures.append(f"the walker walked only {walked:.0f} px (200 or more expected)")
            if back < -3:
                failures.append(f"the walker stepped {-back:.2f} px back in a frame (3 at most)")
            failures += check_style(frames) + check_hop(frames)

    for text in failures:
        print("FAIL: " + text)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
