#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: install what is missing, build, run every C++ test (ctest) and every
# Python test (pytest), then the C++ tests again built by clang-14 (the library must build and
# pass with both compilers). This is what CI runs (.ci/run). HAIRMESH_SKIP_CLANG=1 skips the
# second compiler (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
JOBS=${JOBS:-2}
ctest --test-dir build --output-on-failure -j "$JOBS"
if [ -f python/pyproject.toml ]; then
    ./scripts/test-python.sh
fi
if [ -z "${HAIRMESH_SKIP_CLANG:-}" ]; then
    BENCH=OFF ./scripts/build-clang.sh
fi
