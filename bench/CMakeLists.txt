# SPDX-License-Identifier: Apache-2.0
# Benchmarks: not tests. Run with scripts/bench.sh; results go to docs/benchmarks.md.
file(GLOB HAIRMESH_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# bench_sim needs its peer (Bullet) and is added by sim/bench.cmake only when Bullet is found.
list(FILTER HAIRMESH_BENCHES EXCLUDE REGEX "bench_sim\\.cpp$")
foreach(src ${HAIRMESH_BENCHES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE hairmesh hairmesh_fixtures TBB::tbb)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
file(GLOB HAIRMESH_BENCH_MODULES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/bench.cmake)
foreach(module ${HAIRMESH_BENCH_MODULES})
    include(${module})
endforeach()
