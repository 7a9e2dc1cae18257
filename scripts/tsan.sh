#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ThreadSanitizer over the threaded tests (docs/reliability.md): growth (test_strands,
# test_threads), styling (test_style), the solver (test_solve), subdivision (test_subdiv),
# plugin loading (test_plugin) and the C API from several threads (test_capi_threads), built
# with clang-14 -fsanitize=thread -O1 in build-tsan/ (library and tests instrumented; Debian's
# TBB is not, see tests/tsan.supp).
# (the tests set their own thread counts; elsewhere TBB uses every core).
# tests/tsan.supp hides races whose racing access is TBB's own code (race_top); of the other
# reports, one where a racing access runs inside a TBB task cannot be judged (the scheduler's
# synchronisation is invisible) and is counted as a hand-off; one where no TBB task is involved
# is a finding and fails the script. Logs: build-tsan/tsan/<test>.log (.ours: the findings).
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
# Splits a log's reports in two: those where a racing access runs inside a TBB task (a frame of
# TBB's headers or library in its stack: the hand-offs TSan cannot see through Debian's
# uninstrumented scheduler, docs/reliability.md) and the rest, where no TBB task is involved:
# those are findings. Prints "HANDOFF OURS", and the summary lines of OURS to stderr.
classify() {
    awk '
        /^WARNING: ThreadSanitizer/ { inrep = 1; tbb = 0; access = 0; next }
        inrep && /^  (Read|Write|Atomic read|Atomic write|Previous)/ { access = 1; next }
        inrep && /^  (Location|Thread|Mutex)/ { access = 0; next }
        inrep && access && /libtbb\.so|oneapi\/tbb\// { tbb = 1 }
        inrep && /^SUMMARY: ThreadSanitizer/ {
            if (tbb) handoff++; else { ours++; print > "/dev/stderr" }
            inrep = 0
        }
        END { printf "%d %d\n", handoff, ours }' "$1"
}

status=0
for t in "${TESTS[@]}"; do
    log=$PWD/$B/tsan/$t.log
    start=$(date +%s)
    rc=0
    (cd $B/tests && nice "../bin/$t" >"$log" 2>&1) || rc=$?
    read -r handoff ours < <(classify "$log" 2>"$log.ours")
    echo "tsan: $t: exit $rc, $ours reports outside TBB tasks (findings)," \
        "$handoff at TBB hand-offs, $(( $(date +%s) - start )) s"
    if [ "$ours" -gt 0 ]; then
        status=1
        head -20 "$log.ours"
    fi
done
exit $status
