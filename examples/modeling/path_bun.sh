#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# docs/modeling-bun.png: the crown of the bundled scalp extruded along a looping path (twist
# 360 degrees, end scale 0.45) with `hairmesh edit --extrude-path`, grown and rendered by the
# POV-Ray plugin. Usage: examples/modeling/path_bun.sh [BUILD_DIR] [OUT.png]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/docs/modeling-bun.png}
H=$BUILD/bin/hairmesh
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
"$H" new "$ROOT/examples/data/head.obj" --group scalp --extrude 2 --distance 0.8 \
    -o "$WORK/base.hmesh"
# The path starts at the crown faces' centroid (anchor=yes) and loops up and back.
"$H" edit "$WORK/base.hmesh" --extrude-path "class=tip sphere=0,11.6,0,2.5 \
path=0,0,0,0,1.5,-0.5,1.5,2.6,-1.8,0,3.4,-3,-1.5,2.6,-1.8,0,1.9,-1.1 layers=16 twist=360 \
scale=0.45" -o "$WORK/bun.hmesh"
"$H" grow "$WORK/bun.hmesh" --count 20000 --seed 1 --samples-per-segment 6 \
    --options "azimuth=60;elevation=15;angle=28;width-scale=3;color=0.35,0.2,0.1" \
    -o "$WORK/bun.pov"
(cd "$WORK" && povray +Ibun.pov +Obun.png +FN +W400 +H300 -D +WT2 >/dev/null 2>&1)
cp "$WORK/bun.png" "$OUT"
echo "wrote $OUT"
