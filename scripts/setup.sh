#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One command on a fresh Debian 12 machine: install what is missing, configure, build, and run the
# main job on a bundled example (grow 100,000 strands from examples/data/short_cut.hmesh and
# render them on the bundled head with the preview renderer: build/out/short_cut.png).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p build/out
./build/bin/hairmesh grow examples/data/short_cut.hmesh --count 100000 --seed 1 -o build/out/short_cut.hair
./build/bin/hairmesh info examples/data/short_cut.hmesh
./build/bin/hairmesh render examples/data/short_cut.hmesh --head examples/data/head.obj \
    --count 100000 --seed 1 --azimuth 35 --elevation 20 --size 400x300 --spp 16 \
    -o build/out/short_cut.png
