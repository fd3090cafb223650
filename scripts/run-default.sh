#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what spbpm needs, builds it
# and renders the default job into renders/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p renders
./build/renderer/spbpm render scenes/cornell-box/scene.yaml -o renders/cornell-box.exr --time-limit 60
echo "wrote renders/cornell-box.exr, .png and .json"
