#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: install what is missing, build, run every C++ test (ctest) and every
# Python test (pytest). This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
JOBS=${JOBS:-2}
ctest --test-dir build --output-on-failure -j "$JOBS"
if [ -f python/pyproject.toml ]; then
    ./scripts/test-python.sh
fi
