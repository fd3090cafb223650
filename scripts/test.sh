#!/usr/bin/env bash
# The test suite on a fresh Debian 12 machine: installs what spbpm and its tests
# need; checks that every include runs down the layers (scripts/check_layers.py)
# and that each plugin's key table matches its code and the scene-format doc
# (scripts/check_scene_keys.py); builds it and runs every test through ctest
# (the short regression queue among them); then the map-sharing tests again in a ThreadSanitizer build
# (std::thread only: Debian's TBB is not instrumented); then the fuzzers of the
# scene loader, 30 s (scripts/fuzz.sh), and a part of the suite under ASan+UBSan;
# then the Slurm backend on a one-node cluster started for it
# (tests/slurm/test_slurm.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
python3 scripts/check_layers.py       # every include runs down the layers (docs/architecture.md)
python3 scripts/check_scene_keys.py   # each plugin's key table against its code and docs/scene-format.md
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")

cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPBPM_SANITIZE=thread >/dev/null
cmake --build build-tsan -j"$(nproc)" --target spbpm_parallel_tests
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build-tsan/tests/spbpm_parallel_tests "[tsan]"

bash scripts/fuzz.sh 30

# The tests of the film, checkpoints, queues, photon maps, media, grids and
# sampling again under ASan+UBSan, in the fuzzing build (its libraries are
# instrumented already), less the long renders of the hard cases, scale
# invariance and the exact rooms, and the statistical agreement tests: their
# power bounds hold for the release build's sample sequences, and clang's
# differ (one firefly more fails a bound; the code paths run in the others).
# tests/sanitizers/ubsan.supp: library headers' own UB.
cmake --build build-fuzz -j"$(nproc)" --target spbpm_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/tests/sanitizers/ubsan.supp" \
  build-fuzz/tests/spbpm_tests "[checkpoint],[queue],[mitsuba]~[agreement],[photonmap],[output],[density_grid],[sparse_grid],[split],[media]~[hard]~[robustness]~[exact]~[agreement],[sampling]"

bash tests/slurm/test_slurm.sh build/renderer/spbpm
