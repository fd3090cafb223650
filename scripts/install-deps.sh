#!/usr/bin/env bash
# Installs everything spbpm needs to build, run and test, from Debian 12 packages.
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
  libtinyobjloader-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev \
  libpng-dev >/dev/null
