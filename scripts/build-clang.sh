#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The second compiler: configure (once) build-clang/ with clang-14, build it and run the C++
# tests there. The library must build and pass with GCC (scripts/build.sh) and clang alike;
# scripts/test.sh (CI) runs it after the GCC suite, without the benchmarks (BENCH=OFF). Extra
# arguments go to ctest (e.g. -R solve).
#   ./scripts/build-clang.sh            # build and run every C++ test
#   BUILD_ONLY=1 ./scripts/build-clang.sh
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
CLANG=${CLANG:-clang-14}
CLANGXX=${CLANGXX:-clang++-14}
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
    # Paths relative to the checkout, so a CI clone or a second worktree hits the same cache.
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
    LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if [ ! -f build-clang/CMakeCache.txt ]; then
    CC=$CLANG CXX=$CLANGXX cmake -S . -B build-clang -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DHAIRMESH_BUILD_BENCH="${BENCH:-ON}" "${LAUNCHER[@]}"
fi
cmake --build build-clang -j "$JOBS"
if [ -z "${BUILD_ONLY:-}" ]; then
    ctest --test-dir build-clang --output-on-failure -j "$JOBS" "$@"
fi
