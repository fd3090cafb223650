#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) into build-fuzz/ and runs
# each for SECONDS (default 30): the scene loader from the project's scenes, the
# VDB reader from scenes/smoke/smoke.vdb. Exits non-zero on the first crash, hang,
# leak or sanitizer report, leaving the input that caused it in build-fuzz/.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPBPM_FUZZ=ON >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target spbpm-fuzz-scene-loader spbpm-fuzz-vdb-reader

# A corrupt size may ask for petabytes: as in a normal build, new must then
# throw std::bad_alloc (which the reader turns into an error), not abort.
export ASAN_OPTIONS="allocator_may_return_null=1:${ASAN_OPTIONS:-}"

run() {  # NAME SEEDS...
  local name="$1"; shift
  local corpus="build-fuzz/corpus-$name"
  mkdir -p "$corpus"
  cp -n "$@" "$corpus"/ 2>/dev/null || true
  echo "fuzzing $name for $seconds s"
  (cd build-fuzz && "./tests/fuzz/spbpm-fuzz-$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -max_len=65536 -print_final_stats=1 "corpus-$name" 2>&1 | tail -25)
}
run scene-loader scenes/*/scene.yaml tests/scenes/*.yaml configs/*.yaml
run vdb-reader scenes/smoke/smoke.vdb
