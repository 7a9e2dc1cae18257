#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One command on a fresh Debian 12 machine: install what is missing, configure, build, and run the
# main job on a bundled example (grow 100,000 strands from examples/data/short_cut.hmesh).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p build/out
./build/bin/hairmesh grow examples/data/short_cut.hmesh --count 100000 --seed 1 -o build/out/short_cut.hair
./build/bin/hairmesh info examples/data/short_cut.hmesh
