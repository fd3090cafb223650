#!/usr/bin/env python3
"""Prints how spbpm's renders of the Mitsuba verification scenes agree with Mitsuba 3's.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/xml_agreement.py [NAME ...] [--spbpm build/renderer/spbpm] \\
        [--renders 8] [--iterations 256] [--integrator pt]

For each tests/scenes/mitsuba/NAME.xml (default: every scene with a reference in
tests/references/mitsuba/), spbpm renders the scene --renders times with seeds
1, 2, ...; the spread of those renders' block means gives spbpm's standard
errors, the reference's JSON gives Mitsuba's. It prints the image's mean against
Mitsuba's, and over the blocks the mean and largest |z| (the difference in
standard errors of the difference), the largest difference relative to the
block's scale (as tests/render_check.h scales it) and the worst blocks. Mitsuba
(pip install mitsuba) reads the EXRs.
"""
import argparse
import glob
import json
import os
import subprocess
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def luminance(img):
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*")
    ap.add_argument("--spbpm", default=os.path.join(ROOT, "build/renderer/spbpm"))
    ap.add_argument("--renders", type=int, default=8)
    ap.add_argument("--iterations", type=int, default=256)
    ap.add_argument("--integrator", default="pt")
    args = ap.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    names = args.names or sorted(os.path.splitext(os.path.basename(p))[0]
                                 for p in glob.glob(os.path.join(ROOT, "tests/references/mitsuba/*.json")))
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            ref = json.load(open(os.path.join(ROOT, "tests/references/mitsuba", name + ".json")))
            B, bx, by = ref["block"], ref["blocks_x"], ref["blocks_y"]
            blocks, whole = [], []
            for seed in range(1, args.renders + 1):
                out = os.path.join(tmp, name + ".exr")
                subprocess.run([args.spbpm, "render", os.path.join(ROOT, "tests/scenes/mitsuba", name + ".xml"), "-o", out,
                                "--integrator", args.integrator, "--iterations", str(args.iterations),
                                "--seed", str(seed), "-q"], check=True)
                Y = luminance(np.array(mi.Bitmap(out), dtype=np.float64))
                whole.append(Y.mean())
                blocks.append(Y.reshape(by, B, bx, B).mean(axis=(1, 3)).ravel())
            blocks = np.array(blocks)
            m, se = blocks.mean(0), blocks.std(0, ddof=1) / np.sqrt(len(blocks))
            rm, rse = np.array(ref["block_luminance"]), np.array(ref["block_standard_error"])
            error = np.maximum(np.hypot(se, rse), 1e-12)
            z = np.abs(m - rm) / error
            scale = np.maximum(0.5 * (m + rm), 0.5 * (np.mean(whole) + ref["luminance"]))
            worst = np.argsort(-z)[:4]
            print(f"{name}: image {np.mean(whole):.5f} vs Mitsuba {ref['luminance']:.5f} "
                  f"(ratio {np.mean(whole) / ref['luminance']:.4f}); blocks: mean |z| {z.mean():.2f}, max |z| {z.max():.2f}, "
                  f"max |diff| {100 * (np.abs(m - rm) / scale).max():.2f} % of the block's scale, "
                  f"largest se of the difference {100 * (error / scale).max():.2f} %; worst blocks (index, z, diff %): "
                  + ", ".join(f"({b}, {z[b]:.1f}, {100 * (m[b] - rm[b]) / scale[b]:+.2f})" for b in worst))


if __name__ == "__main__":
    main()
