# SPDX-License-Identifier: Apache-2.0
# bench_render traces the same curves through bare Embree as its peer, so it links Embree.
find_package(embree 3 REQUIRED)
target_link_libraries(bench_render PRIVATE embree)
target_compile_definitions(bench_render PRIVATE
    HAIRMESH_BENCH_DATA="${PROJECT_SOURCE_DIR}/examples/data"
    HAIRMESH_BENCH_CLI="$<TARGET_FILE:hairmesh_cli>")
