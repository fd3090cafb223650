#!/bin/sh
# Renders the Mitsuba 3 references of tests/references/ one after the other,
# niced and on one thread so that it can run beside a build. Each run can be
# stopped and started again: finished passes are kept in
# $TMPDIR/spbpm-make-reference/NAME and are not rendered twice. Raising
# --passes later extends a reference with more passes of the same kind.
# Run from the repository root:  nohup sh bench/references/render_references.sh > /tmp/refs.log 2>&1 &
set -e
export DRJIT_LIBLLVM_PATH=${DRJIT_LIBLLVM_PATH:-/usr/lib/x86_64-linux-gnu/libLLVM-19.so}
PY=${PYTHON:-python3}
# --max-depth 65: how the checked-in references were made (one segment more
# than the scenes' 64; the difference is far below the noise).
# Cornell box: 40 x 1024 spp (about 24 min on one core), estimated error ~0.65 %.
nice -n 19 $PY bench/references/make_reference.py scenes/cornell-box/scene.yaml \
    -o tests/references/cornell-box.exr --spp-per-pass 1024 --passes 40 --threads 1 --max-depth 65 \
    --png "${TMPDIR:-/tmp}/spbpm-refs-cornell-box.png"
# Caustics: 40 x 1024 spp (about 19 min on two threads), estimated error ~1.7 %.
nice -n 19 $PY bench/references/make_reference.py scenes/cornell-caustics/scene.yaml \
    -o tests/references/cornell-caustics.exr --spp-per-pass 1024 --passes 40 --threads 2 \
    --png "${TMPDIR:-/tmp}/spbpm-refs-cornell-caustics.png"
# Participating media (volpath): need pyopenvdb for the smoke grid
# (apt-get install -y python3-openvdb). Figures in README.md.
# Fog box: 29 x 1024 spp, about 4.2/sqrt(spp): estimated error ~2.4 %
# (about 60-80 min on two free cores; 1 % would need ~180k spp).
nice -n 19 $PY bench/references/make_reference.py scenes/fog-box/scene.yaml \
    -o tests/references/fog-box.exr --spp-per-pass 1024 --passes 29 --threads 2 \
    --png "${TMPDIR:-/tmp}/spbpm-refs-fog-box.png"
# Smoke: the VDB cloud over a glass sphere: 23 x 256 spp, about 2.1/sqrt(spp):
# estimated error ~2.8 % (62 min on two shared cores; 1 % would need ~45k spp).
nice -n 19 $PY bench/references/make_reference.py scenes/smoke/scene.yaml \
    -o tests/references/smoke.exr --spp-per-pass 256 --passes 23 --threads 2 \
    --png "${TMPDIR:-/tmp}/spbpm-refs-smoke.png"
