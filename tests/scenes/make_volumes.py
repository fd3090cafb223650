#!/usr/bin/env python3
"""Writes the Mitsuba .vol grids of tests/scenes/mitsuba/ (Mitsuba's gridvolume
format, as its documentation gives it: "VOL", version 3, encoding 1 (float32),
the resolution, the channels, a bounding box, then the values, x fastest):

- cells.vol: 5 x 4 x 3 cells of seeded random densities in [0.2, 3], its box
  [-1, -0.5, 0] to [1, 0.5, 0.6]: coarse enough that a render shows every cell's
  trilinear slopes, and read with use_grid_bbox;
- plume.vol: 24^3 cells of a smoke plume in the unit cube, two soft blobs over a
  layer that is densest on the bottom face, so that the cells at the faces of
  the box are not zero and the render sees how a grid ends (the edge cells held
  out to the faces, nothing beyond).

tests/scenes/mitsuba/volumes.xml renders them, bench/references/probe_volume.py
looks cells.vol up with Mitsuba. The values are seeded: the files are the same
at every run.

    python3 tests/scenes/make_volumes.py
"""
import math
import os
import random
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mitsuba")


def write_vol(path, resolution, box, values):
    nx, ny, nz = resolution
    assert len(values) == nx * ny * nz
    with open(path, "wb") as f:
        f.write(b"VOL\x03")
        f.write(struct.pack("<i", 1))
        f.write(struct.pack("<4i", nx, ny, nz, 1))
        f.write(struct.pack("<6f", *box))
        f.write(struct.pack("<%df" % len(values), *values))


def plume(x, y, z):
    """Density at the unit cube's point (x, y, z): z is up in the grid."""
    def blob(cx, cy, cz, r, peak):
        d2 = (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2
        return peak * math.exp(-d2 / (r * r))
    layer = 1.5 * math.exp(-z / 0.15)
    return layer + blob(0.4, 0.5, 0.45, 0.18, 6.0) + blob(0.65, 0.45, 0.75, 0.12, 4.0)


def main():
    rng = random.Random(20)
    cells = [round(rng.uniform(0.2, 3.0), 4) for _ in range(5 * 4 * 3)]
    write_vol(os.path.join(HERE, "cells.vol"), (5, 4, 3), (-1, -0.5, 0, 1, 0.5, 0.6), cells)
    n = 24
    values = [plume((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n) for k in range(n) for j in range(n) for i in range(n)]
    write_vol(os.path.join(HERE, "plume.vol"), (n, n, n), (0, 0, 0, 1, 1, 1), values)


if __name__ == "__main__":
    main()
