#!/usr/bin/env python3
"""Authors toonamp's sample scenes (assets/scenes/*.json) and the sample sprite
(assets/sprites/jelly.png) in code. Everything here is drawn by us; run it again after editing.

    python3 assets/tools/make_scenes.py

The scenes recreate the examples of "Motion Amplifiers" (CHI 2016): the bouncing ball
(Fig. 3, 9), the rocket (Fig. 4), the flower pot (Fig. 5), the bird (Fig. 10), the fox
(Fig. 12), the rat on a cart, the snake (Fig. 11), plus a PNG sprite, and a comet on a zigzag
of 150-degree turns with every amplifier on (the paper's own limitation, Fig. 21b).
"""
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "scenes")
SPRITES = os.path.join(HERE, "..", "sprites")

INK = "#2b2b2b"


def r2(v):
    return round(v, 2)


def stroke(points, color=INK, width=None):
    """points: [(x, y)] or [(x, y, w)]."""
    out = []
    for p in points:
        w = p[2] if len(p) > 2 else (width if width is not None else 4)
        out.append([r2(p[0]), r2(p[1]), r2(w)])
    return {"color": color, "points": out}


def circle(cx, cy, rx, ry=None, n=48, w=4, a0=0.0, a1=2 * math.pi, taper=False):
    ry = rx if ry is None else ry
    pts = []
    for i in range(n + 1):
        t = a0 + (a1 - a0) * i / n
        ww = w * (0.4 + 0.6 * math.sin(math.pi * i / n)) if taper else w
        pts.append((cx + rx * math.cos(t), cy + ry * math.sin(t), ww))
    return pts


def line(points, w=4, taper=False, n=None):
    """A polyline through points, resampled; taper thins both ends like a pen."""
    pts = []
    segs = len(points) - 1
    n = n or 8 * segs
    for i in range(n + 1):
        s = i / n * segs
        k = min(int(s), segs - 1)
        f = s - k
        x = points[k][0] + (points[k + 1][0] - points[k][0]) * f
        y = points[k][1] + (points[k + 1][1] - points[k][1]) * f
        ww = w * (0.35 + 0.65 * math.sin(math.pi * i / n)) if taper else w
        pts.append((x, y, ww))
    return pts


def curve(f, t0, t1, n=40, w=4, taper=False):
    pts = []
    for i in range(n + 1):
        t = t0 + (t1 - t0) * i / n
        x, y = f(t)
        ww = w * (0.35 + 0.65 * math.sin(math.pi * i / n)) if taper else w
        pts.append((x, y, ww))
    return pts


def samples(path, period, n=60):
    """Translation samples of a closed or open path f(s), s in [0,1], recorded at even times."""
    x0, y0 = path(0.0)
    out = []
    for i in range(n + 1):
        s = i / n
        x, y = path(s)
        out.append([r2(period * s), r2(x - x0), r2(y - y0)])
    return out


def rect_poly(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def scene(name, width, height, background, strokes, objects, fps=25, seconds=0):
    doc = {
        "toonamp": 1,
        "canvas": {"width": width, "height": height, "background": background},
        "playback": {"fps": fps, "seconds": seconds},
        "strokes": strokes,
        "objects": objects,
    }
    with open(os.path.join(SCENES, name + ".json"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def bouncing_ball():
    # The classic bounce: slow at the top, fastest at the ground; stretched on the way down and
    # up, squashed on contact (the profile dips below the neutral line at u = 0.5).
    period = 1.2
    ball = [stroke(circle(240, 96, 36, w=5), "#d6336c"),
            stroke(curve(lambda t: (240 + 22 * math.cos(t), 96 + 22 * math.sin(t)), 3.6, 4.6, n=12, w=5, taper=True), "#ffffff")]
    drop = 384 - 96
    path = [[r2(period * i / 40), 0, r2(drop * (1 - abs(1 - 2 * i / 40)))] for i in range(41)]
    ground = [stroke(line([(40, 424), (440, 424)], w=4, taper=True), "#5c4033"),
              stroke(circle(240, 432, 44, 5, w=3), "#00000033")]
    obj = {
        "name": "ball",
        "strokes": ball,
        "lattice": {"resolution": 10},
        "motion": {"kind": "translation", "period": period, "samples": path},
        "amplifiers": {
            # Gravity's timing: speed grows like sqrt(drop), so the ball hangs at the top
            # without stalling there.
            "slow_in_out": {"enabled": True, "profile": {"knots": [[0, 0.15], [0.2, 0.6], [0.5, 1], [0.8, 0.6], [1, 0.15]]}},
            "squash_stretch": {"enabled": True, "strength": 0.45,
                               "profile": {"knots": [[0, 0], [0.3, 0.5], [0.46, 0.9], [0.5, -1], [0.54, 0.9], [0.7, 0.5], [1, 0]]}},
        },
    }
    scene("bouncing_ball", 480, 480, "#fdf6e3", ground, [obj])


def impact():
    # Game mode: the ball is thrown by a game's physics (the scene's "bounce" motion: a free
    # flight, no energy lost, so it loops; two frames on the floor at each landing) and squashes
    # on each landing through World::impact, then stretches as it takes off and along its flight
    # by speed (driven squash & stretch).
    ball = [stroke(circle(240, 388, 36, w=5), "#1c7ed6"),
            stroke(curve(lambda t: (240 + 22 * math.cos(t), 388 + 22 * math.sin(t)), 3.6, 4.6, n=12, w=5, taper=True), "#ffffff")]
    ground = [stroke(line([(40, 426), (440, 426)], w=4, taper=True), "#5c4033")]
    obj = {
        "name": "ball",
        "strokes": ball,
        "lattice": {"resolution": 10},
        "motion": {"kind": "bounce", "height": 260, "gravity": 2600, "contact": 0.08, "normal": [0, -1]},
        "amplifiers": {
            "squash_stretch": {"enabled": True, "strength": 0.2, "driven_full_speed": 1200},
            "impact": {"enabled": True, "strength": 0.55, "full_speed": 1160, "recovery": 0.5, "wobble": 1},
        },
    }
    scene("impact", 480, 480, "#f1f8ff", ground, [obj])


def rocket():
    period = 2.0
    cx, base = 200, 440
    body = [
        stroke(line([(cx - 22, base), (cx - 22, base - 90), (cx, base - 140), (cx + 22, base - 90), (cx + 22, base), (cx - 22, base)], w=4), "#364fc7"),
        stroke(circle(cx, base - 80, 10, w=3), "#4dabf7"),
        stroke(line([(cx - 22, base - 30), (cx - 40, base + 6), (cx - 22, base)], w=4), "#e03131"),
        stroke(line([(cx + 22, base - 30), (cx + 40, base + 6), (cx + 22, base)], w=4), "#e03131"),
        stroke(line([(cx - 12, base + 6), (cx, base + 28), (cx + 12, base + 6)], w=3, taper=True), "#f59f00"),
    ]
    up = 560
    path = [[r2(period * i / 20), 0, r2(-up * (i / 20))] for i in range(21)]
    stars = [stroke([(x, y, s)], "#adb5bd") for x, y, s in [(60, 60, 5), (320, 90, 4), (110, 200, 3), (350, 260, 5), (40, 330, 3)]]
    pad = [stroke(line([(110, base + 34), (290, base + 34)], w=6), "#495057")]
    obj = {
        "name": "rocket",
        "strokes": body,
        "lattice": {"resolution": 10},
        "motion": {"kind": "translation", "period": period, "samples": path},
        "amplifiers": {
            "anticipation": {"enabled": True, "lead": 0.35, "distance": 0.18, "strength": 0.8},
            "slow_in_out": {"enabled": True, "profile": "ramp"},
            "squash_stretch": {"enabled": True, "strength": 0.3, "profile": "ramp"},
        },
    }
    scene("rocket", 400, 520, "#f1f3f5", stars + pad, [obj])


def flower_pot():
    period = 2.4
    px, py = 140, 380
    pot = [
        stroke(line([(px - 40, py - 50), (px + 40, py - 50)], w=6), "#a0522d"),
        stroke(line([(px - 34, py - 46), (px - 26, py), (px + 26, py), (px + 34, py - 46)], w=5), "#a0522d"),
    ]
    plant = [
        stroke(curve(lambda t: (px + 14 * math.sin(t * 2.5), py - 50 - 170 * t), 0, 1, n=30, w=4), "#2f9e44"),
        stroke(curve(lambda t: (px + 40 * t, py - 120 - 30 * math.sin(math.pi * t)), 0, 1, n=14, w=4, taper=True), "#40c057"),
        stroke(curve(lambda t: (px - 38 * t, py - 160 - 26 * math.sin(math.pi * t)), 0, 1, n=14, w=4, taper=True), "#40c057"),
        stroke(circle(px + 14 * math.sin(2.5), py - 232, 16, w=5), "#f783ac"),
        stroke([(px + 14 * math.sin(2.5), py - 232, 10)], "#ffd43b"),
    ]
    path = [[r2(period * i / 40), r2(220 * (1 - abs(1 - 2 * i / 40))), 0] for i in range(41)]
    table = [stroke(line([(30, py + 4), (590, py + 4)], w=5), "#5c4033")]
    obj = {
        "name": "flower_pot",
        "strokes": pot + plant,
        "lattice": {"resolution": 12},
        "roles": [{"role": "rigid", "polygon": rect_poly(px - 48, py - 60, px + 48, py + 12)}],
        "motion": {"kind": "translation", "period": period, "samples": path},
        "amplifiers": {
            "slow_in_out": {"enabled": True},
            "follow_through": {"enabled": True, "strength": 0.08},
        },
    }
    scene("flower_pot", 620, 420, "#fff9db", table, [obj])


def bird():
    period = 3.0
    bx, by = 120, 200
    body = [
        stroke(circle(bx, by, 34, 22, w=4), "#1971c2"),
        stroke(circle(bx + 36, by - 16, 14, w=4), "#1971c2"),
        stroke(line([(bx + 49, by - 19), (bx + 64, by - 14), (bx + 49, by - 10)], w=3), "#f08c00"),
        stroke([(bx + 40, by - 20, 4)], INK),
        stroke(curve(lambda t: (bx - 30 - 26 * t, by - 4 + 10 * math.sin(math.pi * t)), 0, 1, n=10, w=4, taper=True), "#1971c2"),
    ]
    wings = [
        stroke(curve(lambda t: (bx - 10 + 30 * t, by - 18 - 60 * math.sin(math.pi * t * 0.9)), 0, 1, n=16, w=4, taper=True), "#339af0"),
        stroke(curve(lambda t: (bx - 24 + 30 * t, by - 16 - 46 * math.sin(math.pi * t * 0.9)), 0, 1, n=16, w=3, taper=True), "#339af0"),
    ]

    def flight(s):
        # Across the sky in two swoops, then round again (Fig. 10's flight).
        return (bx + 380 * s, by + 55 * math.sin(2 * math.pi * 2 * s))

    clouds = [stroke(circle(x, y, r, r * 0.5, w=3), "#ced4da") for x, y, r in [(520, 70, 40), (300, 380, 50), (80, 400, 30)]]
    obj = {
        "name": "bird",
        "strokes": body + wings,
        "lattice": {"resolution": 12},
        "roles": [{"role": "rigid", "polygon": [[bx - 60, by - 10], [bx + 70, by - 40], [bx + 70, by + 30], [bx - 60, by + 30]]}],
        "motion": {"kind": "translation", "period": period, "samples": samples(flight, period, 72)},
        "amplifiers": {
            "slow_in_out": {"enabled": True, "profile": {"knots": [[0, 0.35], [0.25, 1], [0.5, 0.45], [0.75, 1], [1, 0.35]]}},
            "squash_stretch": {"enabled": True, "strength": 0.25},
            "follow_through": {"enabled": True, "strength": 0.12},
            "staging": {"enabled": True, "threshold": 120, "density": 5, "length": 30, "width": 2.5},
        },
    }
    scene("bird", 640, 440, "#e7f5ff", clouds, [obj])


def fox():
    period = 2.0
    fx, fy = 220, 330  # feet
    body = [
        stroke(circle(fx, fy - 60, 40, 56, w=5), "#e8590c"),
        stroke(circle(fx, fy - 140, 30, 26, w=5), "#e8590c"),
        stroke(line([(fx - 26, fy - 154), (fx - 20, fy - 190), (fx - 4, fy - 164)], w=4), "#e8590c"),
        stroke(line([(fx + 4, fy - 164), (fx + 20, fy - 190), (fx + 26, fy - 154)], w=4), "#e8590c"),
        stroke([(fx - 10, fy - 144, 5)], INK),
        stroke([(fx + 10, fy - 144, 5)], INK),
        stroke(circle(fx, fy - 50, 20, 30, w=3), "#fff4e6"),
    ]
    tail = [
        stroke(curve(lambda t: (fx + 36 + 110 * t, fy - 20 - 90 * math.sin(math.pi * t * 0.8)), 0, 1, n=24, w=14, taper=True), "#e8590c"),
        stroke(curve(lambda t: (fx + 36 + 110 * t, fy - 20 - 90 * math.sin(math.pi * t * 0.8)), 0.8, 1, n=6, w=10), "#fff4e6"),
    ]
    rock = [[r2(period * i / 40), r2(0.22 * math.sin(2 * math.pi * i / 40))] for i in range(41)]
    ground = [stroke(line([(40, fy + 6), (460, fy + 6)], w=4, taper=True), "#5c940d")]
    objs = [
        {
            "name": "fox",
            "strokes": body,
            "lattice": {"resolution": 10},
            "motion": {"kind": "rotation", "period": period, "pivot": [fx, fy], "samples": rock},
            "amplifiers": {"slow_in_out": {"enabled": True}},
        },
        {
            "name": "tail",
            "strokes": tail,
            "lattice": {"resolution": 12},
            "roles": [{"role": "rigid", "polygon": rect_poly(fx + 20, fy - 50, fx + 60, fy)}],
            "parent": "fox",
            "amplifiers": {"secondary_motion": {"enabled": True}, "follow_through": {"enabled": True, "strength": 0.1}},
        },
    ]
    scene("fox", 480, 380, "#f4fce3", ground, objs)


def cart():
    period = 2.4
    cx, cy = 120, 300
    cart_strokes = [
        stroke(line([(cx - 60, cy - 40), (cx - 60, cy), (cx + 60, cy), (cx + 60, cy - 40)], w=5), "#862e9c"),
        stroke(circle(cx - 36, cy + 12, 14, w=4), INK),
        stroke(circle(cx + 36, cy + 12, 14, w=4), INK),
        stroke(line([(cx + 60, cy - 30), (cx + 90, cy - 50)], w=4), "#862e9c"),
    ]
    rx, ry = cx, cy - 44
    rat = [
        stroke(circle(rx, ry - 20, 24, 18, w=4), "#868e96"),
        stroke(circle(rx + 26, ry - 34, 10, w=4), "#868e96"),
        stroke(circle(rx + 20, ry - 50, 8, w=3), "#faa2c1"),
        stroke([(rx + 30, ry - 36, 4)], INK),
        stroke(curve(lambda t: (rx - 24 - 40 * t, ry - 14 - 30 * math.sin(math.pi * t)), 0, 1, n=16, w=3, taper=True), "#faa2c1"),
    ]
    path = [[r2(period * i / 40), r2(320 * (1 - abs(1 - 2 * i / 40))), 0] for i in range(41)]
    ground = [stroke(line([(20, cy + 28), (620, cy + 28)], w=4), "#5c4033")]
    objs = [
        {
            "name": "cart",
            "strokes": cart_strokes,
            "lattice": {"resolution": 10},
            "motion": {"kind": "translation", "period": period, "samples": path},
            # A push off and a roll to a stop at each end, without stalling there.
            "amplifiers": {"slow_in_out": {"enabled": True, "profile": {"knots": [[0, 0.3], [0.25, 0.9], [0.5, 1], [0.75, 0.9], [1, 0.3]]}}},
        },
        {
            "name": "rat",
            "strokes": rat,
            "lattice": {"resolution": 10},
            "roles": [{"role": "rigid", "polygon": rect_poly(rx - 26, ry - 10, rx + 26, ry + 4)}],
            "parent": "cart",
            "amplifiers": {"secondary_motion": {"enabled": True}, "follow_through": {"enabled": True, "strength": 0.1}},
        },
    ]
    scene("cart", 640, 360, "#fff5f5", ground, objs)


def snake():
    period = 3.0
    sx, sy = 90, 220
    body = [
        stroke(curve(lambda t: (sx - 70 + 140 * t, sy + 4 * math.sin(6 * t)), 0, 1, n=40, w=14, taper=True), "#2b8a3e"),
        stroke([(sx + 62, sy - 3, 4)], INK),
        stroke(line([(sx + 72, sy + 2), (sx + 84, sy + 2), (sx + 90, sy - 2)], w=2), "#e03131"),
    ]

    def slither(s):
        return (sx + 460 * s, sy + 80 * math.sin(2 * math.pi * 1.5 * s))

    obj = {
        "name": "snake",
        "strokes": body,
        "lattice": {"resolution": 16},
        "motion": {"kind": "translation", "period": period, "samples": samples(slither, period, 90)},
        "amplifiers": {"arcs": {"enabled": True}},
    }
    rocks = [stroke(circle(x, y, r, r * 0.6, w=3), "#adb5bd") for x, y, r in [(200, 380, 22), (470, 90, 18), (600, 360, 26)]]
    scene("snake", 680, 440, "#f8f9fa", rocks, [obj])


def zigzag():
    # A comet darts along a zigzag of 150-degree turns (legs 75 degrees either side of its way),
    # every amplifier on: it eases into each corner, its line of action rounds the corner as
    # tightly as its thickness allows, its tail lags and streams, speed lines trail it, and a
    # spark rides on it (secondary motion). The path is open: at the end the comet starts again from the left.
    period = 4.8
    legs, leg = 5, 200.0
    a = math.radians(75)
    x0, y0 = 150, 292
    corners = [(x0, y0)]
    for k in range(legs):
        px, py = corners[-1]
        corners.append((px + leg * math.cos(a), py - (1 if k % 2 == 0 else -1) * leg * math.sin(a)))

    def bolt(s):
        f = s * legs
        k = min(int(f), legs - 1)
        t = f - k
        (ax, ay), (bx, by) = corners[k], corners[k + 1]
        return (ax + (bx - ax) * t, ay + (by - ay) * t)

    # The comet, pointing the way it goes: a head of radius 9 and a tapering tail, 127 px long.
    hx, hy, r, tip = x0 + 48, y0, 9.0, x0 - 66
    head = [(hx + r * math.cos(t), hy + r * math.sin(t), 4) for t in [-math.pi / 2 + math.pi * i / 40 for i in range(41)]]
    upper = [(hx + (tip - hx) * f, hy + r * (1 - f) * (1 - 0.3 * f), 4 * (1 - 0.7 * f)) for f in [i / 24 for i in range(1, 25)]]
    lower = [(hx + (tip - hx) * f, hy - r * (1 - f) * (1 - 0.3 * f), 4 * (1 - 0.7 * f)) for f in [i / 24 for i in range(23, -1, -1)]]
    comet = [stroke(head + upper + lower, "#e8590c"),
             stroke([(hx - 18 - 70 * i / 16, hy - 3.5 * (1 - 0.6 * i / 16), 2) for i in range(17)], "#f59f00"),
             stroke([(hx - 18 - 70 * i / 16, hy + 3.5 * (1 - 0.6 * i / 16), 2) for i in range(17)], "#f59f00"),
             stroke([(hx + 2, hy - 2, 5)], "#fff4e6")]
    sx, sy = hx - 6, hy - 16
    spark = [stroke([(sx - 6, sy), (sx, sy - 1.5), (sx + 6, sy), (sx, sy + 1.5), (sx - 6, sy)], "#fab005", width=2),
             stroke([(sx, sy - 6), (sx + 1.5, sy), (sx, sy + 6), (sx - 1.5, sy), (sx, sy - 6)], "#fab005", width=2)]
    sky = [stroke([(x, y, w)], "#ced4da") for x, y, w in [(40, 40, 4), (520, 60, 5), (90, 300, 3), (500, 300, 4), (300, 24, 3)]]
    objs = [
        {
            "name": "comet",
            "strokes": comet,
            "lattice": {"resolution": 16},
            # The head and the front of the body hold their shape; the tail streams behind.
            "roles": [{"role": "rigid", "polygon": rect_poly(x0 - 30, y0 - 30, x0 + 80, y0 + 30)}],
            "motion": {"kind": "translation", "period": period, "samples": samples(bolt, period, 100)},
            "amplifiers": {
                # Brisk all the way, slowing into each sharp turn and out of it, as an animator
                # would time a zigzag.
                "slow_in_out": {"enabled": True, "profile": {"knots": [[0, 0.45], [0.5, 1], [1, 0.45]]},
                                "slow_points": [{"u": k / legs, "depth": 0.5, "width": 0.04} for k in range(1, legs)]},
                "squash_stretch": {"enabled": True, "strength": 0.3},
                "follow_through": {"enabled": True, "strength": 0.3},
                "arcs": {"enabled": True},
                "anticipation": {"enabled": True, "lead": 0.12, "distance": 0.15},
                "staging": {"enabled": True, "threshold": 160, "density": 4, "length": 16, "width": 2.5},
            },
        },
        {
            "name": "spark",
            "strokes": spark,
            "lattice": {"resolution": 6},
            "parent": "comet",
            # Locked to the comet's node under it (a lattice this small has no tail to lag).
            "amplifiers": {"secondary_motion": {"enabled": True}},
        },
    ]
    scene("zigzag", 560, 340, "#f3f0ff", sky, objs)


def png(path, w, h, pixel):
    rows = b""
    for y in range(h):
        rows += b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(w))
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(data)


def jelly_pixel(x, y, w=128, h=128):
    """A jelly blob with eyes and a shine, anti-aliased by 4x4 supersampling."""
    acc = [0.0, 0.0, 0.0, 0.0]
    for sy in range(4):
        for sx in range(4):
            u = (x + (sx + 0.5) / 4) / w * 2 - 1
            v = (y + (sy + 0.5) / 4) / h * 2 - 1
            # dome: flat bottom, round top
            inside = (u * u) / 0.8 + ((v - 0.15) ** 2) / (0.75 if v < 0.15 else 0.5) < 1 and v < 0.8
            if not inside:
                continue
            c = (64, 192, 87)
            if (u + 0.3) ** 2 + (v + 0.05) ** 2 < 0.012 or (u - 0.3) ** 2 + (v + 0.05) ** 2 < 0.012:
                c = (33, 37, 41)
            elif (u + 0.42) ** 2 / 0.02 + (v + 0.35) ** 2 / 0.006 < 1:
                c = (235, 251, 238)
            elif v > 0.2 and abs(u) < 0.25 and (u * u + (v - 0.2) ** 2) < 0.04 and v < 0.32:
                c = (201, 42, 42)
            elif ((u * u) / 0.8 + ((v - 0.15) ** 2) / (0.75 if v < 0.15 else 0.5)) > 0.8:
                c = (43, 138, 62)
            for i in range(3):
                acc[i] += c[i]
            acc[3] += 1
    if acc[3] == 0:
        return (0, 0, 0, 0)
    return (int(acc[0] / acc[3]), int(acc[1] / acc[3]), int(acc[2] / acc[3]), int(255 * acc[3] / 16))


def sprite():
    png(os.path.join(SPRITES, "jelly.png"), 128, 128, jelly_pixel)
    period = 1.4
    x0, y0 = 176, 136
    hop = [[r2(period * i / 40), 0, r2(-150 * math.sin(math.pi * i / 40))] for i in range(41)]
    obj = {
        "name": "jelly",
        "sprite": {"image": "../sprites/jelly.png", "min": [x0, y0 + 150], "max": [x0 + 128, y0 + 278], "columns": 16, "rows": 16},
        "lattice": {"resolution": 10},
        "roles": [{"role": "rigid", "polygon": rect_poly(x0, y0 + 250, x0 + 128, y0 + 290)}],
        "motion": {"kind": "translation", "period": period, "samples": hop},
        "amplifiers": {
            "slow_in_out": {"enabled": True, "profile": {"knots": [[0, 1], [0.5, 0], [1, 1]]}},
            "squash_stretch": {"enabled": True, "strength": 0.35,
                               "profile": {"knots": [[0, -1], [0.12, 0.8], [0.5, 0], [0.88, 0.8], [1, -1]]}},
            "follow_through": {"enabled": True, "strength": 0.15},
        },
    }
    floor = [stroke(line([(60, y0 + 282), (420, y0 + 282)], w=4, taper=True), "#5c4033")]
    scene("sprite", 480, 440, "#fff0f6", floor, [obj])


if __name__ == "__main__":
    os.makedirs(SCENES, exist_ok=True)
    os.makedirs(SPRITES, exist_ok=True)
    for make in (bouncing_ball, rocket, flower_pot, bird, fox, cart, snake, sprite, zigzag, impact):
        make()
