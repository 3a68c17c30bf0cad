#!/usr/bin/env python3
"""Writes the small images the plate scenes (examples/plates/*.rig) project.

    python3 examples/plates/make_plate_textures.py      # from the repository root

Standard library only (the PNG writer of ../textures/make_textures.py);
deterministic (fixed seeds), so re-running gives the same bytes. The images:

- rain.0001.png ... rain.0024.png   an animated cookie (Plate 6): 64 x 64
      grey, light through a rainy window, with the streaks' shadows moving
      down a little each frame. Every streak falls a whole number of image
      heights over the 24 frames, so the loop has no seam.
- rearspot.png    the cookie of Plate 3's rear cone light: a soft round pool
      broken by a few leaf shadows (128 x 128).

The plates also use ../textures/blinds.png, leaves.png and lensring.png.
"""
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(HERE, "..", "textures"))
from make_textures import clamp8, smooth, write_png  # noqa: E402


def rain(n=64, frames=24, drops=36):
    rnd = random.Random(6)
    streaks = []
    for _ in range(drops):
        x = rnd.uniform(0, n)
        y0 = rnd.uniform(0, n)
        length = rnd.uniform(5, 11)
        # Image heights per loop: 2 or 3, so frame 25 would be frame 1.
        speed = n * rnd.choice([2, 3]) / frames
        depth = rnd.uniform(0.45, 0.75)
        streaks.append((x, y0, length, speed, depth))
    for f in range(1, frames + 1):
        rows = []
        for j in range(n):
            row = []
            for i in range(n):
                v = 1.0
                for x, y0, length, speed, depth in streaks:
                    dx = abs(i + 0.5 - x)
                    if dx > 1.2:
                        continue
                    head = (y0 + speed * (f - 1)) % n
                    # Distance behind the head along the fall, wrapped.
                    dy = (head - (j + 0.5)) % n
                    if dy > length:
                        continue
                    across = 1 - smooth(0.3, 1.2, dx)
                    along = smooth(0, 1.5, dy) * (1 - smooth(length * 0.4, length, dy))
                    v = min(v, 1 - depth * across * along)
                row.append(clamp8(v))
            rows.append(row)
        write_png(os.path.join(HERE, "rain.%04d.png" % f), n, n, rows, 1)


def rearspot(n=128):
    rnd = random.Random(3)
    leaves = []
    for _ in range(9):
        cx, cy = rnd.uniform(0.2, 0.8), rnd.uniform(0.2, 0.8)
        a = rnd.uniform(0.06, 0.11)
        b = a * rnd.uniform(0.35, 0.55)
        th = rnd.uniform(0, math.pi)
        leaves.append((cx, cy, a, b, math.cos(th), math.sin(th)))
    rows = []
    for j in range(n):
        row = []
        for i in range(n):
            x, y = (i + 0.5) / n, (j + 0.5) / n
            r = math.hypot(x - 0.5, y - 0.5) * 2
            v = 1 - smooth(0.6, 0.95, r)
            dark = 0.0
            for cx, cy, a, b, c, s in leaves:
                dx, dy = x - cx, y - cy
                u, w = (dx * c + dy * s) / a, (-dx * s + dy * c) / b
                dark = max(dark, 1 - smooth(0.6, 1.3, u * u + w * w))
            row.append(clamp8(v * (1 - 0.85 * dark)))
        rows.append(row)
    write_png(os.path.join(HERE, "rearspot.png"), n, n, rows, 1)


if __name__ == "__main__":
    rain()
    rearspot()
