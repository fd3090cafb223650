#!/usr/bin/env python3
"""Renders a Mitsuba 3 XML scene with Mitsuba itself, as a reference for spbpm.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/render_xml_reference.py tests/scenes/mitsuba/surfaces.xml \\
        -o tests/references/mitsuba/surfaces.exr [--passes 16] [--spp-per-pass 1024] [--block 8]

The scene is rendered in independent passes (seeds 1, 2, ...); the reference is
their mean. Beside it, NAME.json records how it was made and, for the accuracy
tests, the image's mean luminance and that of every block of --block x --block
pixels (row-major), each with its standard error from the spread of the passes' block means: a pixel
filter wider than a pixel correlates neighbouring pixels, so the blocks' errors
are measured, not summed from pixels. Mitsuba (pip install mitsuba) is needed
here only; the tests read the files.
"""
import argparse
import datetime
import json
import os
import sys
import time

import numpy as np


def luminance(img):
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]


def block_means(Y, block):
    h, w = Y.shape
    by, bx = (h + block - 1) // block, (w + block - 1) // block
    out = np.zeros((by, bx))
    for j in range(by):
        for i in range(bx):
            out[j, i] = Y[j * block:(j + 1) * block, i * block:(i + 1) * block].mean()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", help="the Mitsuba XML scene")
    ap.add_argument("-o", "--output", required=True, help="the reference EXR (NAME.json goes beside it)")
    ap.add_argument("--passes", type=int, default=16)
    ap.add_argument("--spp-per-pass", type=int, default=1024)
    ap.add_argument("--block", type=int, default=8)
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("-D", dest="defines", action="append", default=[], help="NAME=VALUE, as mitsuba -D")
    args = ap.parse_args()
    if args.passes < 2:
        sys.exit("render_xml_reference.py: at least two passes, for the error")

    import mitsuba as mi
    mi.set_variant(args.variant)
    params = dict(d.split("=", 1) for d in args.defines)
    scene = mi.load_file(args.scene, **params)
    start = time.time()
    passes = []
    for k in range(args.passes):
        img = np.array(mi.render(scene, spp=args.spp_per_pass, seed=k + 1), dtype=np.float64)[..., :3]
        passes.append(img)
        print(f"pass {k + 1}/{args.passes}", file=sys.stderr)
    mean = np.mean(passes, axis=0)
    blocks = np.array([block_means(luminance(p), args.block) for p in passes])
    block_mean = blocks.mean(axis=0)
    block_se = blocks.std(axis=0, ddof=1) / np.sqrt(args.passes)
    whole = np.array([luminance(p).mean() for p in passes])

    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    mi.Bitmap(mean.astype(np.float32), pixel_format=mi.Bitmap.PixelFormat.RGB).write(args.output)
    record = {
        "scene": os.path.relpath(args.scene),
        "renderer": "mitsuba",
        "mitsuba_version": mi.__version__,
        "variant": args.variant,
        "defines": params,
        "width": int(mean.shape[1]),
        "height": int(mean.shape[0]),
        "passes": args.passes,
        "spp_per_pass": args.spp_per_pass,
        "spp": args.passes * args.spp_per_pass,
        "seconds": round(time.time() - start, 1),
        "luminance": round(float(whole.mean()), 8),
        "luminance_standard_error": round(float(whole.std(ddof=1) / np.sqrt(args.passes)), 8),
        "block": args.block,
        "blocks_x": int(block_mean.shape[1]),
        "blocks_y": int(block_mean.shape[0]),
        "block_luminance": [round(float(v), 8) for v in block_mean.ravel()],
        "block_standard_error": [round(float(v), 8) for v in block_se.ravel()],
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    with open(os.path.splitext(args.output)[0] + ".json", "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
