# SPDX-License-Identifier: Apache-2.0
target_compile_definitions(bench_resynth PRIVATE
    HAIRMESH_BENCH_DATA="${PROJECT_SOURCE_DIR}/examples/data")
