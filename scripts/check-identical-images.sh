#!/usr/bin/env bash
# Checks that a change leaves every fixed-seed image bit for bit as it was:
# builds BASE (a commit, default HEAD) in a worktree beside build/, renders the
# same cases with both spbpm commands and compares the EXRs' pixels bit for bit
# (every layer: the image, the light components and the error estimate; not the
# header, whose provenance differs), with the Python module of build/.
#   bash scripts/check-identical-images.sh [BASE]
# The cases: each scene with each integrator and parallelization method, on 2
# threads, a fixed seed and iteration count. Semisync runs one synchronous
# group per thread, which shares maps between groups (its flux sums and N then
# depend on thread timing, so two runs of one build differ), and also a single
# group, which does not. Exit status 1 if any image differs.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-HEAD}
root=$PWD
work=$root/build-identical
rm -rf "$work/out"
mkdir -p "$work/out"
if [ ! -d "$work/src" ]; then git worktree add --detach "$work/src" "$base" >/dev/null; fi
git -C "$work/src" checkout -q --detach "$base"
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
cmake --build "$work/build" --target spbpm >/dev/null
cmake --build build --target spbpm >/dev/null

cases=(
  "spbpm sync:--method sync"
  "spbpm async:--method async"
  "spbpm semisync-1:--method semisync --groups 1"
  "pt:--integrator pt"
  "spbpm caustics only:--method sync --effects caustics"
  "spbpm depth 3:--method sync --max-depth 3"
)
# Every channel of two EXRs equal, bit for bit.
same_pixels() {
  PYTHONPATH=build/python /usr/bin/python3 -c '
import sys, numpy, spbpm
a, b = (spbpm.read_exr(path) for path in sys.argv[1:])
sys.exit(0 if a.keys() == b.keys() and all(numpy.array_equal(a[k].view(numpy.uint32), b[k].view(numpy.uint32)) for k in a) else 1)' "$1" "$2"
}
failed=0
for scene in scenes/*/scene.yaml; do
  name=$(basename "$(dirname "$scene")")
  for c in "${cases[@]}"; do
    label=${c%%:*}; args=${c#*:}
    tag="$name-${label// /-}"
    # shellcheck disable=SC2086
    "$work/build/renderer/spbpm" render "$work/src/$scene" -o "$work/out/$tag.base.exr" --threads 2 --iterations 4 --seed 7 -q $args
    # shellcheck disable=SC2086
    build/renderer/spbpm render "$scene" -o "$work/out/$tag.new.exr" --threads 2 --iterations 4 --seed 7 -q $args
    if same_pixels "$work/out/$tag.base.exr" "$work/out/$tag.new.exr"; then echo "identical  $tag"
    else echo "DIFFERENT  $tag"; failed=1; fi
  done
done
exit $failed
