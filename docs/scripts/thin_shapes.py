#!/usr/bin/env python3
"""Writes two shapes unlike the shared models, for docs/BENCHMARKS.md §17: a table
top on four legs 0.02 thick (table.obj) and a lattice of 64 small boxes of four
heights (lattice.obj), into the folder given (default: the current one)."""
import sys

def box(v, f, lo, hi):
    b = len(v)
    for i in range(8):
        v.append((hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]))
    for a, c, d, e in [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]:
        f.append((b + a, b + c, b + d))
        f.append((b + a, b + d, b + e))

def write(path, v, f):
    with open(path, "w") as o:
        for p in v:
            o.write("v %g %g %g\n" % p)
        for t in f:
            o.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))

out = sys.argv[1] if len(sys.argv) > 1 else "."
v, f = [], []
box(v, f, (-0.5, 0.48, -0.3), (0.5, 0.5, 0.3))
for x in (-0.45, 0.43):
    for z in (-0.25, 0.23):
        box(v, f, (x, 0, z), (x + 0.02, 0.48, z + 0.02))
write(out + "/table.obj", v, f)
v, f = [], []
for i in range(8):
    for j in range(8):
        h = 0.05 + 0.1 * ((i * 3 + j * 5) % 4)
        box(v, f, (i * 0.12, 0, j * 0.12), (i * 0.12 + 0.06, h, j * 0.12 + 0.06))
write(out + "/lattice.obj", v, f)
