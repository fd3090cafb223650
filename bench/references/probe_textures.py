#!/usr/bin/env python3
"""Probes Mitsuba 3's textures and texture coordinates, as references for spbpm's.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/probe_textures.py -o tests/references/mitsuba/texture-probe.json

Three parts, all read by tests/test_textures.cpp:
- lookups: each texture of TEXTURES (bitmap over the files of tests/scenes/textures,
  every filter and wrap mode, raw, to_uv; checkerboard), written with spbpm's
  keys and evaluated by Mitsuba's plugin at random uv in [-1.5, 2.5]^2;
- environments: Mitsuba's envmap of tests/scenes/textures/sky.exr (plain, and
  scaled and turned by a to_world) seen along random directions;
- hits: rays cast at the shapes of tests/scenes/mitsuba/uv-probe.xml, with the
  point, uv, shading frame tangent (sh_frame.s) and dp_du, dp_dv Mitsuba finds. Only hits where uv is stable are kept: the uv
  found again by rays whose origins are moved by 1e-4 differs by less than 1e-3
  (no seam, pole, edge or silhouette), so that spbpm's tessellated disk and
  cylinder meet the same uv there.
"""
import argparse
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TEXTURE_DIR = os.path.join(ROOT, "tests", "scenes", "textures")

SCALE_SHIFT = [[2, 0.5, 0, 0.1], [0, 3, 0, 0.2], [0, 0, 1, 0], [0, 0, 0, 1]]
TEXTURES = [
    {"type": "bitmap", "filename": "grid.png"},
    {"type": "bitmap", "filename": "grid.png", "filter_type": "nearest", "wrap_mode": "mirror"},
    {"type": "bitmap", "filename": "grid.png", "wrap_mode": "clamp", "to_uv": SCALE_SHIFT},
    {"type": "bitmap", "filename": "grid.png", "filter_type": "nearest", "raw": True},
    {"type": "bitmap", "filename": "grey.png", "wrap_mode": "mirror"},
    {"type": "bitmap", "filename": "linear.exr", "filter_type": "bilinear", "wrap_mode": "repeat"},
    {"type": "bitmap", "filename": "linear.exr", "filter_type": "nearest", "wrap_mode": "clamp", "raw": True},
    {"type": "checkerboard"},
    {"type": "checkerboard", "color0": [0.9, 0.1, 0.2], "color1": 0.05, "to_uv": SCALE_SHIFT},
]


def f32(values):
    """Single-precision values, as Mitsuba used them, in the fewest digits that keep them."""
    return [float(np.format_float_positional(np.float32(v), unique=True)) for v in values]


def mitsuba_texture(mi, spec):
    d = {}
    for key, value in spec.items():
        if key == "filename":
            d[key] = os.path.join(TEXTURE_DIR, value)
        elif key == "to_uv":
            d[key] = mi.ScalarTransform4f(value)
        elif key in ("color0", "color1"):
            d[key] = {"type": "rgb", "value": value if isinstance(value, list) else [value] * 3}
        else:
            d[key] = value
    return mi.load_dict(d)


def lookups(mi, rng):
    out = []
    for spec in TEXTURES:
        texture = mitsuba_texture(mi, spec)
        rows = []
        for u, v in rng.uniform(-1.5, 2.5, size=(48, 2)).astype(np.float32):
            si = mi.SurfaceInteraction3f()
            si.uv = mi.Point2f(float(u), float(v))
            c = texture.eval(si)
            rows.append(f32([u, v, c[0], c[1], c[2]]))
        out.append({"texture": spec, "lookups": rows})
    return out


ENVIRONMENTS = [
    {"filename": "sky.exr"},
    {"filename": "sky.exr", "scale": 2.5, "transform": [[0.8660254, 0, 0.5, 0], [0.25, 0.8660254, -0.4330127, 0],
                                                        [-0.4330127, 0.5, 0.75, 0], [0, 0, 0, 1]]},
]


def environments(mi, rng):
    """Mitsuba's envmap seen along random directions (and its to_world, a rotation)."""
    out = []
    for spec in ENVIRONMENTS:
        d = {"type": "envmap", "filename": os.path.join(TEXTURE_DIR, spec["filename"]), "scale": spec.get("scale", 1.0)}
        if "transform" in spec:
            d["to_world"] = mi.ScalarTransform4f(spec["transform"])
        emitter = mi.load_dict(d)
        rows = []
        for w in rng.normal(size=(64, 3)):
            w = (w / np.linalg.norm(w)).astype(np.float32)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(-w)
            c = emitter.eval(si)
            rows.append(f32([w[0], w[1], w[2], c[0], c[1], c[2]]))
        out.append({"envmap": spec, "lookups": rows})
    return out


def hits(mi, rng, count):
    scene = mi.load_file(os.path.join(ROOT, "tests", "scenes", "mitsuba", "uv-probe.xml"))
    out = []
    for _ in range(count):
        target = rng.uniform([-5.5, -9, -1.5], [5.5, 5.5, 1.5])
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        origin = (target - 30 * direction).astype(np.float32)
        direction = direction.astype(np.float32)
        si = scene.ray_intersect(mi.Ray3f(origin.tolist(), direction.tolist()))
        if not si.is_valid():
            continue
        stable = True
        for k in range(6):
            jitter = np.zeros(3)
            jitter[k // 2] = 1e-4 if k % 2 else -1e-4
            sj = scene.ray_intersect(mi.Ray3f((origin + jitter).tolist(), direction.tolist()))
            if not sj.is_valid() or max(abs(float(sj.uv[0] - si.uv[0])), abs(float(sj.uv[1] - si.uv[1]))) > 1e-3:
                stable = False
                break
        if stable:
            out.append({"o": f32(origin), "d": f32(direction), "p": f32(si.p), "uv": f32(si.uv), "s": f32(si.sh_frame.s),
                        "dpdu": f32(si.dp_du), "dpdv": f32(si.dp_dv)})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--rays", type=int, default=3000)
    args = ap.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(23)
    record = {"mitsuba_version": mi.__version__, "variant": "scalar_rgb",
              "lookups": lookups(mi, rng), "environments": environments(mi, rng), "hits": hits(mi, rng, args.rays)}
    with open(args.output, "w") as f:
        json.dump(record, f, separators=(",", ":"))
    print(f"{args.output}: {sum(len(t['lookups']) for t in record['lookups'])} lookups, {len(record['hits'])} stable hits")


if __name__ == "__main__":
    main()
