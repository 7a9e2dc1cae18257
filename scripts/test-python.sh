#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Python tests: installs the package the way the README says (pip install ./python) into a
# virtual environment under the build folder, then runs pytest on python/tests. scripts/test.sh
# calls it after building. For speed it links the library that build already holds
# (HAIRMESH_PREBUILT) instead of compiling it a second time, and keeps pip's build folder so a
# re-run only rebuilds what changed. BUILD_DIR=... picks another build tree (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(cd "${BUILD_DIR:-build}" && pwd)
PY=${PYTHON:-python3}
VENV="$BUILD_DIR/python-venv"
if [ ! -f "$BUILD_DIR/lib/libhairmesh.so" ]; then
    echo "test-python: $BUILD_DIR/lib/libhairmesh.so is missing; run ./scripts/build.sh first" >&2
    exit 1
fi
# numpy, pytest, scikit-build-core and pybind11 come from the interpreter (install-deps.sh).
if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv --system-site-packages "$VENV" || rm -rf "$VENV"
fi
VPY="$VENV/bin/python"
if [ ! -x "$VPY" ]; then
    echo "test-python: no venv module; installing into $PY itself" >&2
    VPY="$PY"
fi
echo "test-python: pip install ./python (library from $BUILD_DIR)"
"$VPY" -m pip install -q --no-build-isolation --no-deps \
    -Cbuild-dir="$BUILD_DIR/python-wheel" \
    -Ccmake.define.HAIRMESH_PREBUILT="$BUILD_DIR" \
    ./python
# Run from outside python/ so that 'import hairmesh' is the installed package.
cd "$BUILD_DIR"
"$VPY" -m pytest -q -p no:cacheprovider "$OLDPWD/python/tests" "$@"
