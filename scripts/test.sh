#!/usr/bin/env bash
# The test suite on a fresh Debian 12 machine: installs what spbpm needs, builds
# it and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build && ctest --output-on-failure -j"$(nproc)"
