#!/usr/bin/env bash
# Configure (once) and build into build/. Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
if [ ! -f build/CMakeCache.txt ] || [ $# -gt 0 ]; then
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build build -j "$JOBS"
