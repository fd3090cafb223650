#!/usr/bin/env bash
# Configures and builds spbpm (Release) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
# The Python module is built for Debian's python3, whose numpy and pybind11 the
# set-up installs (not for another python3 earlier on PATH).
python=()
[ -x /usr/bin/python3 ] && python=(-DPython_EXECUTABLE=/usr/bin/python3)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${python[@]}" >/dev/null
cmake --build build -j"$(nproc)"
