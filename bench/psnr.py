#!/usr/bin/env python3
"""PSNR of images against a reference, for bench/compare.sh's "time to a clean frame".

usage: psnr.py REFERENCE.exr IMAGE.exr [IMAGE.exr ...]
prints one line per IMAGE: `<psnr dB> <IMAGE>` (`inf` when identical)

Definition: over the linear R, G, B of every pixel of the beauty, each value
clamped to [0, 1] (what a display shows), peak 1:

    MSE  = mean over pixels and the 3 channels of (clamp(a) - clamp(b))^2
    PSNR = 10 log10(1 / MSE)  dB

The beauty is the channels R, G, B of the EXR's unnamed layer: lightrig
writes R, G, B, A (32-bit float) next to its light layers, Z, N.* and id;
Mitsuba's hdrfilm writes R, G, B. Alpha and every other channel are
ignored. Run by the peers venv's python (Mitsuba's Bitmap reads the EXR).
"""
import math
import sys

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")


def beauty(path):
    """The R, G, B channels of an EXR as a float64 (h, w, 3) array, clamped to [0, 1]."""
    bmp = mi.Bitmap(path)
    names = [bmp.struct_()[i].name for i in range(bmp.channel_count())]
    data = np.array(bmp, copy=False).reshape(bmp.height(), bmp.width(), bmp.channel_count())
    try:
        idx = [names.index(c) for c in ("R", "G", "B")]
    except ValueError:
        sys.exit(f"psnr.py: {path}: no R, G, B channels (has {', '.join(names)})")
    return np.clip(data[:, :, idx].astype(np.float64), 0.0, 1.0)


def psnr(a, b):
    """PSNR in dB of two clamped images of the same shape, peak 1."""
    mse = float(np.mean((a - b) ** 2))
    return math.inf if mse == 0.0 else 10.0 * math.log10(1.0 / mse)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    ref = beauty(sys.argv[1])
    for path in sys.argv[2:]:
        img = beauty(path)
        if img.shape != ref.shape:
            sys.exit(f"psnr.py: {path}: {img.shape[1]}x{img.shape[0]}, "
                     f"the reference {sys.argv[1]} is {ref.shape[1]}x{ref.shape[0]}")
        print(f"{psnr(ref, img):.2f} {path}")


if __name__ == "__main__":
    main()
