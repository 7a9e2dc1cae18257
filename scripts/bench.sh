#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds and runs the benchmarks (bench/bench_*.cpp), each printing a Markdown table; the
# results are pasted into docs/benchmarks.md. Pass names to run some: scripts/bench.sh grow solve
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
    for b in build/bin/bench_*; do names+=("${b#build/bin/bench_}"); done
fi
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/{print $2}') GiB"
for n in "${names[@]}"; do
    echo
    echo "### bench_$n"
    ./build/bin/bench_"$n"
done
