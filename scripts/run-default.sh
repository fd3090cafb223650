#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what spbpm needs, builds it
# and runs the default queue (configs/default-queue.yaml): the project's scenes,
# each to its accuracy target, into renders/default/ with report.html. Run it
# again after an interruption and it goes on where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
status=0
./build/renderer/spbpm batch configs/default-queue.yaml || status=$?
echo "open renders/default/report.html in a browser for the renders and their accuracy"
exit "$status"
