#!/usr/bin/env bash
# Builds libFuzzer targets with clang and runs each for SECONDS (default 30):
#   scene-loader  (ASan + UBSan, build-fuzz/), from the project's scenes and queues;
#   vdb-reader    (UBSan, build-fuzz-vdb/), from scenes/smoke/smoke.vdb.
# Exits non-zero on the first crash, hang, leak or sanitizer report, leaving the
# input that caused it in the build folder.
#   bash scripts/fuzz.sh [SECONDS [TARGET...]]    (default target: scene-loader)
#
# The VDB reader is not in the default set: within a minute it finds corrupt
# files on which OpenVDB 10's own readCompressedValues corrupts the heap (a bug
# in the library, not in spbpm's checks; see docs/architecture.md, "Robustness").
# The VDB reader runs without ASan: a corrupt size makes OpenVDB ask for
# terabytes, and ASan's operator new aborts where a normal build throws
# std::bad_alloc, which the reader turns into an error
# (tests/scenes/corrupt-huge-size.vdb is such a file, found this way).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
targets=("${@:-scene-loader}")
build() {  # FOLDER SANITIZERS TARGET
  CC=clang CXX=clang++ cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPBPM_FUZZ=ON \
    -DSPBPM_FUZZ_SANITIZERS="$2" >/dev/null
  cmake --build "$1" -j"$(nproc)" --target "$3"
}

run() {  # FOLDER NAME RSS_LIMIT_MB SEEDS...
  local folder="$1" name="$2" rss="$3"; shift 3
  mkdir -p "$folder/corpus-$name"
  cp -n "$@" "$folder/corpus-$name"/ 2>/dev/null || true
  echo "fuzzing $name for $seconds s"
  (cd "$folder" && "./tests/fuzz/spbpm-fuzz-$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb="$rss" \
      -max_len=65536 -print_final_stats=1 "corpus-$name" 2>&1 | tail -25)
}

for target in "${targets[@]}"; do
  case "$target" in
    scene-loader)
      build build-fuzz address,undefined spbpm-fuzz-scene-loader
      run build-fuzz scene-loader 4096 scenes/*/scene.yaml tests/scenes/*.yaml configs/*.yaml ;;
    vdb-reader)  # no memory limit: a huge allocation must reach the reader as bad_alloc
      build build-fuzz-vdb undefined spbpm-fuzz-vdb-reader
      run build-fuzz-vdb vdb-reader 0 scenes/smoke/smoke.vdb ;;
    *) echo "fuzz.sh: unknown target '$target' (scene-loader, vdb-reader)" >&2; exit 2 ;;
  esac
done
