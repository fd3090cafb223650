#!/usr/bin/env python3
"""Renders Mitsuba 3's blackbody spectrum in its spectral variant, as the reference
for spbpm's blackbody colours (core/blackbody.h).

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
    python3 bench/references/probe_blackbody.py -o tests/references/mitsuba/blackbody-probe.json

Mitsuba's RGB variants cannot render a blackbody; a scene that uses one renders in
a spectral variant, whose film turns the sampled wavelengths into linear sRGB. Each
case of CASES is an area emitter of that radiance filling an orthographic view of
8 x 8 pixels (scalar_spectral, path, box filter, SPP samples a pixel); the JSON
gives each channel's mean over the pixels and its standard error (their spread
over sqrt(64)). tests/test_mitsuba_scenes.cpp compares spbpm's colours with them.
"""
import argparse
import json

import numpy as np

CASES = [
    {"temperature": 1900},
    {"temperature": 2700},
    {"temperature": 4000},
    {"temperature": 6500},
    {"temperature": 12000},
]
PIXELS = 8
SPP = 65536


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_spectral")
    results = []
    for i, case in enumerate(CASES):
        scene = mi.load_dict({
            "type": "scene",
            "integrator": {"type": "path", "max_depth": 1},
            "sensor": {
                "type": "orthographic",
                "to_world": mi.ScalarTransform4f().look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0]),
                "film": {"type": "hdrfilm", "width": PIXELS, "height": PIXELS, "rfilter": {"type": "box"}},
                "sampler": {"type": "independent", "sample_count": SPP, "seed": i},
            },
            "light": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale(10),
                      "emitter": {"type": "area", "radiance": dict(case, type="blackbody")}},
        })
        pixels = np.array(mi.render(scene, spp=SPP), dtype=np.float64).reshape(-1, 3)
        results.append({
            "spectrum": case,
            "rgb": [float(v) for v in pixels.mean(axis=0)],
            "standard_error": [float(v) for v in pixels.std(axis=0, ddof=1) / np.sqrt(len(pixels))],
        })
        print(case, results[-1]["rgb"], results[-1]["standard_error"])
    with open(args.output, "w") as f:
        json.dump({"mitsuba_version": mi.__version__, "variant": "scalar_spectral", "pixels": PIXELS ** 2,
                   "spp": SPP, "cases": results}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
