#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Bit-for-bit check of a refactor: builds tools/reference_outputs.cpp against build/ and prints
# the hashes of every example grown, styled, subdivided and solved, on 1 and 2 threads, on the
# SSE2 and the AVX2 path. Save the output before a change and diff it after.
#   ./scripts/reference-outputs.sh > before.txt; (change, build); ./scripts/reference-outputs.sh | diff before.txt -
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=$(realpath "${BUILD:-build}")
exe="$BUILD/bin/reference_outputs"
${CXX:-g++} -std=c++17 -O2 -I libhairmesh/include -I "$BUILD/libhairmesh/include" \
    tools/reference_outputs.cpp -o "$exe" -L "$BUILD/lib" -lhairmesh -Wl,-rpath,"$BUILD/lib"
for simd in sse2 avx2; do
    echo "# HAIRMESH_SIMD=$simd"
    HAIRMESH_SIMD=$simd "$exe" "$PWD"
done
