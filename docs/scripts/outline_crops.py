#!/usr/bin/env python3
"""Crops of shadow outlines for docs/BENCHMARKS.md §22: the per-pixel reference, ours
without and with the ground detail, and their error maps, side by side, magnified.

    pip install OpenEXR numpy pillow
    outline_crops.py OUT.png X0 Y0 X1 Y1 EXPOSURE REF.exr A.exr [B.exr ...]

Colours are the linear EXR times 2^EXPOSURE through ACES (Narkowicz's fit) and the sRGB
curve, as `viscut render` writes PNG; an error map is |a − r| summed over channels over
the reference's sum, white at 30%.
"""
import sys

import numpy as np
import OpenEXR
from PIL import Image


def read(path):
    ch = OpenEXR.File(path).channels()
    if "RGB" in ch:
        return np.array(ch["RGB"].pixels, dtype=np.float32)
    return np.stack([np.array(ch[c].pixels) for c in "RGB"], -1).astype(np.float32)


def tonemap(x, exposure):
    x = x * 2.0**exposure
    y = np.clip(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0, 1)
    s = np.where(y <= 0.0031308, 12.92 * y, 1.055 * y ** (1 / 2.4) - 0.055)
    return (s * 255 + 0.5).astype(np.uint8)


def error(a, r):
    e = np.abs(a - r).sum(-1) / np.maximum(r.sum(-1), 1e-6)
    return (np.clip(e / 0.3, 0, 1)[..., None] * np.ones(3) * 255).astype(np.uint8)


def main():
    out, x0, y0, x1, y1, exposure = sys.argv[1], *map(int, sys.argv[2:6]), float(sys.argv[6])
    ref, *rest = [read(p)[y0:y1, x0:x1] for p in sys.argv[7:]]
    rows = [tonemap(ref, exposure)]
    rows += [tonemap(a, exposure) for a in rest]
    rows += [error(a, ref) for a in rest]
    im = np.concatenate(rows, 0)
    h, w = im.shape[:2]
    Image.fromarray(im).resize((2 * w, 2 * h), Image.NEAREST).save(out)


main()
