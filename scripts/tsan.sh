#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ThreadSanitizer over the threaded tests (docs/reliability.md): growth (test_strands,
# test_threads), styling (test_style), the solver (test_solve), subdivision (test_subdiv),
# plugin loading (test_plugin) and the C API from several threads (test_capi_threads), built
# with clang-14 -fsanitize=thread -O1 in build-tsan/ (library and tests instrumented; Debian's
# TBB is not, see tests/tsan.supp).
# (the tests set their own thread counts; elsewhere TBB uses every core).
# A report that the suppression file does not cover fails the script; the summary lists the
# reports per binary and the suppressions used.
#   ./scripts/tsan.sh                 # build and run all
#   ./scripts/tsan.sh test_solve      # some binaries
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
B=build-tsan
TESTS=("$@")
[ ${#TESTS[@]} -gt 0 ] ||
    TESTS=(test_strands test_threads test_style test_solve test_subdiv test_plugin test_capi_threads)
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
    LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if [ ! -f $B/CMakeCache.txt ]; then
    CC=clang-14 CXX=clang++-14 cmake -S . -B $B -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_C_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
        -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
        "-DCMAKE_C_FLAGS=-fsanitize=thread" "-DCMAKE_CXX_FLAGS=-fsanitize=thread" \
        "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" \
        "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread" \
        "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=thread" \
        -DHAIRMESH_BUILD_BENCH=OFF "${LAUNCHER[@]}"
fi
# The tests' plugin fixtures and bundled plugins too (test_plugin loads them).
nice cmake --build $B -j "$JOBS" --target "${TESTS[@]}" hairmesh_cli
mkdir -p $B/tsan
export TSAN_OPTIONS="suppressions=$PWD/tests/tsan.supp:halt_on_error=0:print_suppressions=0:second_deadlock_stack=1:report_signal_unsafe=0"
status=0
for t in "${TESTS[@]}"; do
    log=$PWD/$B/tsan/$t.log
    start=$(date +%s)
    rc=0
    (cd $B/tests && nice "../bin/$t" >"$log" 2>&1) || rc=$?
    reports=$(grep -c "WARNING: ThreadSanitizer" "$log" || true)
    echo "tsan: $t: exit $rc, $reports reports outside the suppressions, $(( $(date +%s) - start )) s"
    if [ "$reports" -gt 0 ] || [ "$rc" -ne 0 ]; then
        status=1
        grep -A12 "WARNING: ThreadSanitizer" "$log" | head -60
    fi
done
exit $status
