#!/usr/bin/env python3
"""The include graph of spbpm by folder, checked against its layers.

Every folder of the source belongs to one layer; a file may include files of
its own folder and of folders in lower layers only. Folders on one layer are
siblings and include neither each other. The layers, lowest first, are the
list LAYERS below (docs/architecture.md draws them). The script prints the
graph by folder (each arrow with its number of includes) and exits 1, naming
file and line, on an include that runs upwards or sideways, or on a folder no
layer holds (a new folder needs its place in LAYERS).

    python3 scripts/check_layers.py [--quiet]
"""
import os
import re
import sys
from collections import Counter

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Lowest first. Within one entry, folders are siblings.
LAYERS = [
    ["renderer/core"],                       # vectors, colours, transforms, random numbers, the scene-file node
    ["media"],                               # phase functions, media, majorants, tracking (OpenVDB inside)
    ["renderer/geometry"],                   # shapes, the Embree scene, surface hits
    ["renderer/textures"],                   # images (OpenImageIO inside) and the textures over surfaces
    ["renderer/materials", "renderer/lights"],
    ["renderer/scene/mitsuba"],              # Mitsuba 3's XML scenes, read into scene descriptions
    ["renderer/scene"],                      # the scene, its loader, the camera, the effects it can produce
    ["renderer/film", "renderer/parallel"],  # the running image and its error; thread arrangements, masks, map sharing
    ["renderer/integrators/common"],         # what every integrator shares: the interface, tracing, settings, stats
    ["renderer/integrators/path", "renderer/integrators/spbpm"],
    ["renderer/integrators"],                # the registry, the render settings, the progressive loop
    ["renderer/output"],                     # EXR, PNG, JSON, checkpoints, the cost curve
    ["jobs"],                                # the batch runner and the Slurm backend
    ["renderer/app", "renderer/python", "bench", "media/tools"],  # the commands (and the Python module)
]

# Include roots: "core/x.h" is renderer/core/x.h, "media/x.h" media/x.h, "jobs/x.h" jobs/x.h.
TOP_LEVEL_MODULES = {"media", "jobs"}
SOURCE_FOLDERS = ["renderer", "media", "jobs", "bench"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def rank_of():
    ranks = {}
    for rank, folders in enumerate(LAYERS):
        for folder in folders:
            ranks[folder] = rank
    return ranks


def included_folder(include, including_folder):
    if "/" not in include:
        return including_folder
    folder = os.path.dirname(include)
    top = folder.split("/")[0]
    return folder if top in TOP_LEVEL_MODULES else "renderer/" + folder


def sources():
    for top in SOURCE_FOLDERS:
        for folder, _, files in os.walk(os.path.join(ROOT, top)):
            for name in sorted(files):
                if name.endswith((".h", ".cpp")):
                    yield os.path.relpath(os.path.join(folder, name), ROOT)


def main():
    quiet = "--quiet" in sys.argv
    ranks = rank_of()
    edges = Counter()
    problems = []
    for path in sources():
        source = os.path.dirname(path)
        if source not in ranks:
            problems.append(f"{path}: the folder {source} is on no layer (add it to LAYERS in scripts/check_layers.py)")
            continue
        with open(os.path.join(ROOT, path), encoding="utf-8") as f:
            for line_number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = included_folder(m.group(1), source)
                if target == source:
                    continue
                edges[(source, target)] += 1
                if target not in ranks:
                    problems.append(f"{path}:{line_number}: includes {m.group(1)}, in {target}, which is on no layer")
                elif ranks[target] >= ranks[source]:
                    way = "sideways" if ranks[target] == ranks[source] else "upwards"
                    problems.append(f"{path}:{line_number}: includes {m.group(1)}: {source} -> {target} runs {way}")
    if not quiet:
        print("The include graph by folder (layers lowest first; includes per arrow):")
        for rank, folders in enumerate(LAYERS):
            for folder in folders:
                arrows = sorted((t, n) for (s, t), n in edges.items() if s == folder)
                targets = ", ".join(f"{t} ({n})" for t, n in arrows) or "-"
                print(f"  {rank:2d} {folder:32s} -> {targets}")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"check_layers: {len(problems)} include(s) break the layers", file=sys.stderr)
        return 1
    print(f"check_layers: {sum(edges.values())} includes between {len(ranks)} folders, all downwards")
    return 0


if __name__ == "__main__":
    sys.exit(main())
