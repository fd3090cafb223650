#!/usr/bin/env python3
"""Probes Mitsuba 3's principled BSDF, as the reference for spbpm's (renderer/materials/principled.h).

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/probe_principled.py -o tests/references/mitsuba/principled-probe.json

Each parameter set of CASES is loaded as Mitsuba's principled (scalar_rgb) and
evaluated at seeded random pairs of directions in its local frame (z the normal,
x the surface's u): the view wi above the surface (anywhere, for one that
transmits), the light wo anywhere. The JSON gives, per pair, eval (f times the
light's cosine, per channel, for radiance), eval_importance (the same for
importance transport, the view then the light's side) and pdf, which
tests/test_microfacet.cpp compares with spbpm's.
"""
import argparse
import json

import numpy as np

CASES = [
    {},
    {"base_color": [0.8, 0.3, 0.2], "roughness": 0.3, "metallic": 0.4, "spec_tint": 0.6, "sheen": 0.7,
     "sheen_tint": 0.5, "clearcoat": 0.8, "clearcoat_gloss": 0.6, "specular": 0.7},
    {"base_color": [0.9, 0.6, 0.3], "roughness": 0.4, "anisotropic": 0.6, "metallic": 1.0},
    {"base_color": [0.2, 0.5, 0.9], "roughness": 0.8, "flatness": 0.7, "eta": 1.8, "sheen": 1.0},
    {"base_color": [0.6, 0.6, 0.2], "roughness": 0.2, "clearcoat": 0.5, "clearcoat_gloss": 0.2,
     "clearcoat_sampling_rate": 3.0, "diffuse_reflectance_sampling_rate": 0.5, "main_specular_sampling_rate": 2.0},
    {"base_color": [0.9, 0.8, 0.6], "spec_trans": 1.0, "roughness": 0.3, "eta": 1.5},
    {"base_color": [0.4, 0.7, 0.9], "spec_trans": 0.6, "metallic": 0.2, "roughness": 0.5, "anisotropic": 0.4,
     "clearcoat": 0.5, "sheen": 0.5, "specular": 0.6},
]
PAIRS = 200


def unit(rng, upper):
    while True:
        v = rng.normal(size=3)
        v /= np.linalg.norm(v)
        if not upper or v[2] > 0.02:
            return v


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(29)
    probes = []
    for case in CASES:
        d = {"type": "principled"}
        for key, value in case.items():
            d[key] = {"type": "rgb", "value": value} if isinstance(value, list) else value
        bsdf = mi.load_dict(d)
        ctx = mi.BSDFContext()
        pairs = []
        for k in range(PAIRS):
            wi = unit(rng, "spec_trans" not in case or k % 2 == 0)
            wo = unit(rng, k % 5 != 0)  # one in five anywhere, the others above
            si = mi.SurfaceInteraction3f()
            si.sh_frame = mi.Frame3f(mi.ScalarVector3f(0, 0, 1))
            si.sh_frame.s, si.sh_frame.t = mi.ScalarVector3f(1, 0, 0), mi.ScalarVector3f(0, 1, 0)
            si.wi = mi.ScalarVector3f(wi)
            value = bsdf.eval(ctx, si, mi.ScalarVector3f(wo))
            importance = bsdf.eval(mi.BSDFContext(mi.TransportMode.Importance), si, mi.ScalarVector3f(wo))
            pdf = bsdf.pdf(ctx, si, mi.ScalarVector3f(wo))
            pairs.append({"view": [float(c) for c in wi], "light": [float(c) for c in wo],
                          "eval": [float(c) for c in value], "eval_importance": [float(c) for c in importance],
                          "pdf": float(pdf)})
        probes.append({"parameters": case, "pairs": pairs})
    with open(args.output, "w") as f:
        json.dump({"mitsuba_version": mi.__version__, "variant": "scalar_rgb", "probes": probes}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
