#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Configure (once) and build into build/. Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
# ccache, when installed, makes a warm CI run or a second worktree cheap.
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
    # Paths relative to the checkout, so a CI clone or a second worktree hits the same cache.
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
    LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if [ ! -f build/CMakeCache.txt ] || [ $# -gt 0 ]; then
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "$@"
fi
cmake --build build -j "$JOBS"
