#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: install what is missing, build, run every C++ test (ctest) and every
# Python test (pytest), then the C++ tests again in the clang-14 ASan+UBSan tree (the second
# compiler and the whole-library sanitizer run, scripts/build-clang.sh), then every fuzz target's
# corpus replayed and a 12 s run of each (scripts/fuzz.sh). This is what CI runs (.ci/run).
# HAIRMESH_SKIP_CLANG=1 skips the clang tree and the fuzzing; HAIRMESH_SKIP_FUZZ=1 the fuzzing
# (docs/testing.md).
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
    if [ -z "${HAIRMESH_SKIP_FUZZ:-}" ]; then
        ./scripts/fuzz.sh "${FUZZ_SECONDS:-12}"
    fi
fi
