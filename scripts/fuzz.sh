#!/usr/bin/env bash
# Builds libFuzzer targets with clang and runs each for SECONDS (default 30):
#   scene-loader  (ASan + UBSan, build-fuzz/), from the project's scenes and queues;
#   mitsuba-scene (ASan + UBSan, build-fuzz/), from the project's XML scenes;
#   mesh-reader   (ASan + UBSan, build-fuzz/), PLY, OBJ and serialized, from the test meshes;
#   image-reader  (ASan + UBSan, build-fuzz/), PNG, JPEG, EXR and HDR through OpenImageIO, from the test textures;
#   vol-reader    (ASan + UBSan, build-fuzz/), Mitsuba's .vol grids as `vol` media, from the test grids;
#   vdb-reader    (UBSan, build-fuzz-vdb/), from scenes/smoke/smoke.vdb.
# Exits non-zero on the first crash, hang, leak or sanitizer report, leaving the
# input that caused it in the build folder.
#   bash scripts/fuzz.sh [SECONDS [TARGET...]]    (default targets: scene-loader, mitsuba-scene, mesh-reader, image-reader, vol-reader)
#
# OpenVDB reads a grid in a child process (DensityGrid::load): on some damaged
# files OpenVDB 10's own readCompressedValues corrupts the heap; that ends the
# child only, and the load is refused with an error naming the file. Each
# input forks, and ASan's shadow memory makes a fork slow (a few inputs a
# second), so the VDB reader runs under UBSan alone, and is not in the default
# set (CI runs the default). Set SPBPM_FUZZ_KEEP_CRASHES=DIR to collect the
# inputs on which OpenVDB's reader crashed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
if [ "$#" -gt 0 ]; then targets=("$@"); else targets=(scene-loader mitsuba-scene mesh-reader image-reader vol-reader); fi
build() {  # FOLDER SANITIZERS TARGET
  CC=clang CXX=clang++ cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPBPM_FUZZ=ON \
    -DSPBPM_FUZZ_SANITIZERS="$2" >/dev/null
  cmake --build "$1" -j"$(nproc)" --target "$3"
}

run() {  # FOLDER NAME RSS_LIMIT_MB MAX_LEN EXTRA_OPTIONS SEEDS...
  local folder="$1" name="$2" rss="$3" len="$4" extra="$5"; shift 5
  mkdir -p "$folder/corpus-$name"
  cp -n "$@" "$folder/corpus-$name"/ 2>/dev/null || true
  echo "fuzzing $name for $seconds s"
  # shellcheck disable=SC2086
  (cd "$folder" && "./tests/fuzz/spbpm-fuzz-$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb="$rss" \
      -max_len="$len" -print_final_stats=1 $extra "corpus-$name" 2>&1 | tail -25)
}

for target in "${targets[@]}"; do
  case "$target" in
    scene-loader)
      build build-fuzz address,undefined spbpm-fuzz-scene-loader
      run build-fuzz scene-loader 4096 65536 "" scenes/*/scene.yaml tests/scenes/*.yaml configs/*.yaml ;;
    mitsuba-scene)
      build build-fuzz address,undefined spbpm-fuzz-mitsuba-scene
      run build-fuzz mitsuba-scene 4096 65536 "" scenes/*/*.xml ;;
    mesh-reader)
      build build-fuzz address,undefined spbpm-fuzz-mesh-reader
      run build-fuzz mesh-reader 4096 65536 "" tests/scenes/*.obj tests/scenes/*.ply tests/scenes/*.serialized ;;
    image-reader)
      build build-fuzz address,undefined spbpm-fuzz-image-reader
      # A header may claim 2^27 texels: 1.5 GiB of linear RGB, and OpenImageIO's own
      # buffers. OpenImageIO's own leak is suppressed by name, which needs whole stacks.
      ASAN_OPTIONS=fast_unwind_on_malloc=0 LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan-openimageio.supp" \
        run build-fuzz image-reader 8192 65536 "" tests/scenes/textures/*.png tests/scenes/textures/*.exr ;;
    vol-reader)
      build build-fuzz address,undefined spbpm-fuzz-vol-reader
      run build-fuzz vol-reader 4096 65536 "" tests/scenes/mitsuba/*.vol ;;
    vdb-reader)  # UBSan only: each input forks a reader, and ASan's shadow memory makes a fork slow.
      # OpenVDB's coverage, in the child, is not the fuzzer's to see: keep the
      # whole smoke.vdb and mutate it, rather than shrink it to what covers as much.
      build build-fuzz-vdb undefined spbpm-fuzz-vdb-reader
      run build-fuzz-vdb vdb-reader 0 262144 "-reduce_inputs=0 -len_control=0" scenes/smoke/smoke.vdb ;;
    *) echo "fuzz.sh: unknown target '$target' (scene-loader, mitsuba-scene, mesh-reader, image-reader, vol-reader, vdb-reader)" >&2; exit 2 ;;
  esac
done
