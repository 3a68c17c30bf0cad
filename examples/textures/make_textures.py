#!/usr/bin/env python3
"""Writes the small images the example scenes project through their lights.

    python3 examples/textures/make_textures.py      # from the repository root

Standard library only (zlib + struct write the PNGs); deterministic (fixed
seeds), so re-running gives the same bytes. The images:

- leaves.png      a dappled-leaf matte (Figs. 18-19, Plate 3): light through
                  foliage, soft-edged blobs of dark leaves on white.
- cutout.png      a cookie-cutter matte (Figs. 17, 19): a four-pane window
                  with a round top, white where light passes.
- testcard.png    a full-color slide (Fig. 20's mandrill, replaced by a test
                  card of our own): color bars, a gradient, a face-like disk.
- blinds.png      venetian-blind stripes (Plate 2).
- lensring.png    a flashlight lens ring (Plate 4).
- checker.png     an 8x8 checker for tests that locate edges.
"""
import math
import os
import random
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write_png(path, width, height, rows, channels):
    """rows: list of bytes objects, each width*channels long (8-bit)."""
    kind = {1: 0, 3: 2}[channels]
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, kind, 0, 0, 0))
    png += chunk(b"sRGB", b"\x00")
    png += chunk(b"IDAT", zlib.compress(raw, 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def clamp8(v):
    return max(0, min(255, int(round(v * 255))))


def smooth(e0, e1, x):
    if x <= e0:
        return 0.0
    if x >= e1:
        return 1.0
    t = (x - e0) / (e1 - e0)
    return t * t * (3 - 2 * t)


def leaves(n=256):
    rnd = random.Random(18)
    blobs = []
    for _ in range(70):
        cx, cy = rnd.random(), rnd.random()
        a = rnd.uniform(0.03, 0.09)
        b = a * rnd.uniform(0.35, 0.6)
        th = rnd.uniform(0, math.pi)
        blobs.append((cx, cy, a, b, math.cos(th), math.sin(th)))
    rows = []
    for j in range(n):
        row = []
        for i in range(n):
            x, y = (i + 0.5) / n, (j + 0.5) / n
            dark = 0.0
            for cx, cy, a, b, c, s in blobs:
                dx, dy = x - cx, y - cy
                u, v = (dx * c + dy * s) / a, (-dx * s + dy * c) / b
                r = u * u + v * v
                if r < 1.6:
                    dark = max(dark, 1.0 - smooth(0.7, 1.4, r))
            row.append(clamp8(1.0 - 0.92 * dark))
        rows.append(row)
    write_png(os.path.join(HERE, "leaves.png"), n, n, rows, 1)


def cutout(n=256):
    rows = []
    for j in range(n):
        row = []
        for i in range(n):
            x, y = (i + 0.5) / n * 2 - 1, 1 - (j + 0.5) / n * 2
            # A window: a rectangle with a round top, split by mullions.
            inside = abs(x) < 0.7 and -0.9 < y < 0.3 or x * x + (y - 0.3) ** 2 < 0.49
            mullion = abs(x) < 0.05 or abs(y + 0.25) < 0.05
            row.append(255 if inside and not mullion else 0)
        rows.append(row)
    write_png(os.path.join(HERE, "cutout.png"), n, n, rows, 1)


def testcard(w=256, h=192):
    bars = [(1, 1, 1), (1, 1, 0), (0, 1, 1), (0, 1, 0), (1, 0, 1), (1, 0, 0), (0, 0, 1), (0, 0, 0)]
    rows = []
    for j in range(h):
        row = []
        for i in range(w):
            x, y = (i + 0.5) / w, (j + 0.5) / h
            if y < 0.55:
                c = bars[min(7, int(x * 8))]
            elif y < 0.7:
                g = x
                c = (g, g, g)
            else:
                c = (0.1, 0.15 + 0.5 * x, 0.6)
            # A warm disk (the mandrill's nose stand-in) in the middle.
            dx, dy = (x - 0.5) * w / h, y - 0.45
            if dx * dx + dy * dy < 0.03:
                c = (0.95, 0.35, 0.2)
            row += [clamp8(v) for v in c]
        rows.append(row)
    write_png(os.path.join(HERE, "testcard.png"), w, h, rows, 3)


def blinds(n=256, slats=9):
    rows = []
    for j in range(n):
        y = (j + 0.5) / n * slats
        f = y - math.floor(y)
        v = smooth(0.05, 0.15, f) * (1 - smooth(0.55, 0.65, f))
        rows.append([clamp8(v)] * n)
    write_png(os.path.join(HERE, "blinds.png"), n, n, rows, 1)


def lensring(n=256):
    rows = []
    for j in range(n):
        row = []
        for i in range(n):
            x, y = (i + 0.5) / n * 2 - 1, (j + 0.5) / n * 2 - 1
            r = math.hypot(x, y)
            v = 0.55 + 0.45 * smooth(0.0, 0.3, r) * (1 - smooth(0.35, 0.45, r))
            v = max(v, smooth(0.62, 0.7, r) * (1 - smooth(0.76, 0.84, r)))
            v *= 1 - smooth(0.92, 1.0, r)
            row.append(clamp8(v))
        rows.append(row)
    write_png(os.path.join(HERE, "lensring.png"), n, n, rows, 1)


def checker(n=64, k=8):
    rows = [[255 if ((i * k // n) + (j * k // n)) % 2 == 0 else 0 for i in range(n)] for j in range(n)]
    write_png(os.path.join(HERE, "checker.png"), n, n, rows, 1)


if __name__ == "__main__":
    leaves()
    cutout()
    testcard()
    blinds()
    lensring()
    checker()
