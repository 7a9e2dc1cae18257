# SPDX-License-Identifier: Apache-2.0
# bench_subdiv compares with OpenSubdiv alone, so it links OpenSubdiv (the library's subdiv/
# module finds it already; cmake/FindOpenSubdiv.cmake).
find_package(OpenSubdiv REQUIRED)
target_link_libraries(bench_subdiv PRIVATE OpenSubdiv::osdCPU)
