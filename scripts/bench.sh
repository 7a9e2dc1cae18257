#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds and runs the benchmarks (bench/bench_*.cpp), each printing a Markdown table; the
# results are pasted into docs/benchmarks.md. Pass names to run some: scripts/bench.sh grow solve
set -euo pipefail
cd "$(dirname "$0")/.."
# Benchmark-only peers (not needed by the library or its tests): Bullet for bench_sim.
BENCH_DEB_PACKAGES=(libbullet-dev)
bmissing=()
for p in "${BENCH_DEB_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || bmissing+=("$p")
done
if [ ${#bmissing[@]} -gt 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "bench: installing ${bmissing[*]}"
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends \
        "${bmissing[@]}" || echo "bench: could not install ${bmissing[*]}; bench_sim is skipped"
fi
# Reconfigure so CMake sees a peer installed just now.
[ -f build/CMakeCache.txt ] && cmake build >/dev/null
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
