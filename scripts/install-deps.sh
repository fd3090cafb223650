#!/usr/bin/env bash
# Installs everything spbpm needs to build and run, from Debian 12 packages;
# with --test, also what the tests need besides (Python, for the layer and
# scene-key checks, and pytest, matplotlib, junitparser, Pillow and pip for the Python
# module's and the reports' tests; Chromium, to open the report;
# clang, for the libFuzzer targets; Slurm and munge, for the cluster test).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libembree-dev libtbb-dev \
  libopenvdb-dev libboost-iostreams-dev \
  libopenexr-dev libimath-dev \
  libopencolorio-dev \
  libyaml-cpp-dev catch2 \
  libtinyobjloader-dev libcli11-dev nlohmann-json3-dev \
  libpng-dev libpugixml-dev zlib1g-dev libopenimageio-dev libssl-dev \
  pybind11-dev python3-dev python3-numpy >/dev/null
if [ "${1:-}" = "--test" ]; then
  $SUDO apt-get install -y -qq --no-install-recommends python3 python3-pytest python3-matplotlib python3-junitparser python3-pil \
    python3-pip python3-setuptools python3-wheel chromium clang libclang-rt-14-dev slurm-wlm munge procps >/dev/null
fi
