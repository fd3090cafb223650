#!/usr/bin/env python3
"""Probes Mitsuba 3's gridvolume, as the reference for spbpm's `vol` medium.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/probe_volume.py -o tests/references/mitsuba/volume-probe.json

Each volume of VOLUMES (the .vol files of tests/scenes/mitsuba, written by
tests/scenes/make_volumes.py: in the unit cube, in the file's own box, and placed
by a to_world) is evaluated by Mitsuba's plugin (eval_1) at seeded random points
of its bounding box, where Mitsuba's heterogeneous medium reads it;
tests/test_density_grid.cpp looks the same points up in spbpm's.
"""
import argparse
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRID_DIR = os.path.join(ROOT, "tests", "scenes", "mitsuba")

TURN = [[0.8, -0.6, 0, 0.3], [0.6, 0.8, 0, -0.2], [0, 0, 1.5, 0.1], [0, 0, 0, 1]]
VOLUMES = [
    {"filename": "cells.vol"},
    {"filename": "cells.vol", "use_grid_bbox": True, "to_world": TURN},
    {"filename": "plume.vol", "to_world": TURN},
]
POINTS = 400


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(23)
    probes = []
    for spec in VOLUMES:
        d = {"type": "gridvolume", "filename": os.path.join(GRID_DIR, spec["filename"])}
        if "use_grid_bbox" in spec:
            d["use_grid_bbox"] = spec["use_grid_bbox"]
        if "to_world" in spec:
            d["to_world"] = mi.ScalarTransform4f(spec["to_world"])
        volume = mi.load_dict(d)
        box = volume.bbox()
        lower, upper = np.array(box.min), np.array(box.max)
        points, values = [], []
        while len(points) < POINTS:
            p = lower + rng.uniform(0, 1, 3) * (upper - lower)
            it = mi.Interaction3f()
            it.p = mi.ScalarPoint3f(p)
            # the box of a turned volume is wider than the volume: keep the points in it
            local = volume_local(spec, p)
            if local is not None and not all(0 <= c <= 1 for c in local):
                continue
            points.append([float(c) for c in p])
            values.append(float(volume.eval_1(it)))
        probes.append({"volume": spec, "points": points, "values": values})
    with open(args.output, "w") as f:
        json.dump({"mitsuba_version": mi.__version__, "probes": probes}, f, indent=1)
        f.write("\n")


def volume_local(spec, p):
    """The point in the volume's unit cube, before any use_grid_bbox."""
    m = np.array(spec.get("to_world", np.eye(4)), dtype=float)
    q = np.linalg.solve(m, np.append(p, 1.0))[:3]
    if spec.get("use_grid_bbox"):
        lower, upper = np.array([-1, -0.5, 0]), np.array([1, 0.5, 0.6])
        q = (q - lower) / (upper - lower)
    return q


if __name__ == "__main__":
    main()
