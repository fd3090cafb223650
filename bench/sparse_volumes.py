#!/usr/bin/env python3
"""bench/sparse_volumes.py: memory and time of production-size sparse OpenVDB volumes.

    python3 bench/sparse_volumes.py [--build build] [--work DIR] [--iterations N] [--kinds blobs,deck]

Writes, with spbpm-make-sparse, two volumes: two 32^3 blobs 1002 voxels apart
(65,536 active voxels in a box of 1002^3), and a deck of cloud of about 1.25e8
active voxels in a box of 2048 x 256 x 1024. Renders each under a sun and a sky
(SPBPM, a few iterations), and the same scene without the medium, and prints
for each: the active voxels, the file's size, the seconds to load and per
iteration, the peak resident memory of the render process (its JSON record's
peak_memory_mib) and of the whole render (/usr/bin/time's, which includes the
process that reads the file), and the render process's memory per active voxel
beyond the scene without the medium.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

SCENE = """camera: {{fov: 40, look_at: {{origin: [0, 2.2, 4.2], target: [0, 0, 0], up: [0, 1, 0]}}}}
film: {{width: 160, height: 90}}
materials: {{bounds: {{type: null}}, ground: {{type: diffuse, reflectance: 0.3}}}}
{media}shapes:
{boundary}  - {{type: rectangle, material: ground, transform: [{{translate: [0, -1.2, 0]}}, {{rotate: {{axis: [1, 0, 0], angle: -90}}}}, {{scale: 6}}]}}
lights:
  - {{type: directional, direction: [0.3, -1, -0.4], irradiance: 3}}
  - {{type: constant, radiance: 0.3}}
render: {{max_depth: 64}}
"""

# name, spbpm-make-sparse kind, the boundary cube's scale (the volume's box), sigma_t
VOLUMES = [
    ("two blobs", "blobs", "1.01", 4),
    ("deck of cloud", "deck", "[2.01, 0.26, 1.01]", 12),
]


def scene_text(vdb, scale, sigma_t):
    if vdb is None:
        return SCENE.format(media="", boundary="")
    media = f"media: {{cloud: {{type: vdb, file: {vdb}, sigma_t: {sigma_t}, albedo: 0.95, phase: {{type: hg, g: 0.5}}}}}}\n"
    boundary = f"  - {{type: cube, material: bounds, interior: cloud, transform: [{{scale: {scale}}}]}}\n"
    return SCENE.format(media=media, boundary=boundary)


def render(spbpm, scene_path, iterations):
    """The render's JSON record, /usr/bin/time's peak resident memory (MiB) and the wall seconds."""
    out = scene_path[:-5] + ".exr"
    start = time.monotonic()
    run = subprocess.run(["/usr/bin/time", "-f", "peak %M", spbpm, "render", scene_path, "-o", out,
                          "--iterations", str(iterations), "-q"], capture_output=True, text=True)
    wall = time.monotonic() - start
    if run.returncode != 0:
        sys.exit(f"sparse_volumes: {scene_path}: {run.stderr.strip()}")
    peak = int(re.search(r"peak (\d+)", run.stderr).group(1)) / 1024
    with open(out[:-4] + ".json") as f:
        return json.load(f), peak, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build", help="the build folder (default: build)")
    parser.add_argument("--work", help="where the volumes and renders go (default: a temporary folder)")
    parser.add_argument("--iterations", type=int, default=4, help="iterations of each render (default 4)")
    parser.add_argument("--kinds", default="blobs,deck", help="the volumes to render (default: blobs,deck)")
    args = parser.parse_args()
    spbpm = os.path.join(args.build, "renderer", "spbpm")
    make = os.path.join(args.build, "media", "spbpm-make-sparse")
    work = args.work or tempfile.mkdtemp(prefix="spbpm-sparse-")
    os.makedirs(work, exist_ok=True)

    empty = os.path.join(work, "empty.yaml")
    with open(empty, "w") as f:
        f.write(scene_text(None, None, None))
    base, base_peak, base_wall = render(spbpm, empty, args.iterations)
    print(f"without a medium: render process {base['peak_memory_mib']:.0f} MiB, whole render {base_peak:.0f} MiB")
    print(f"{'volume':<14} {'active voxels':>14} {'file MiB':>9} {'load s':>7} {'s/iter':>7} "
          f"{'process MiB':>12} {'whole MiB':>10} {'bytes/voxel':>12}")
    for name, kind, scale, sigma_t in VOLUMES:
        if kind not in args.kinds.split(","):
            continue
        vdb = os.path.join(work, kind + ".vdb")
        made = subprocess.run([make, vdb, "--kind", kind], capture_output=True, text=True, check=True)
        active = int(re.search(r"(\d+) active voxels", made.stdout).group(1))
        scene = os.path.join(work, kind + ".yaml")
        with open(scene, "w") as f:
            f.write(scene_text(vdb, scale, sigma_t))
        record, peak, wall = render(spbpm, scene, args.iterations)
        # The run's seconds beyond its render loop's, less the same for the scene
        # without a medium: the grid's load.
        load = (wall - record["seconds"]) - (base_wall - base["seconds"])
        per_iteration = record["seconds"] / record["iterations"]
        process = record["peak_memory_mib"]
        per_voxel = (process - base["peak_memory_mib"]) * 2**20 / active
        print(f"{name:<14} {active:>14,} {os.path.getsize(vdb) / 2**20:>9.1f} {load:>7.1f} {per_iteration:>7.2f} "
              f"{process:>12.0f} {peak:>10.0f} {per_voxel:>12.2f}")


if __name__ == "__main__":
    main()
