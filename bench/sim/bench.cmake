# SPDX-License-Identifier: Apache-2.0
# bench_sim measures against Bullet's btMultiBody (Featherstone) on the same chains. Bullet is a
# benchmark-only dependency (scripts/bench.sh installs libbullet-dev): without it the benchmark
# is not built and nothing else needs it. Debian ships a double-precision build (the -float64
# libraries); ours runs in double, so that is the like-for-like peer.
find_path(HAIRMESH_BULLET_INCLUDE btBulletDynamicsCommon.h PATH_SUFFIXES bullet)
find_library(HAIRMESH_BULLET_DYNAMICS NAMES BulletDynamics-float64)
find_library(HAIRMESH_BULLET_COLLISION NAMES BulletCollision-float64)
find_library(HAIRMESH_BULLET_MATH NAMES LinearMath-float64)
if(HAIRMESH_BULLET_INCLUDE AND HAIRMESH_BULLET_DYNAMICS AND HAIRMESH_BULLET_COLLISION
   AND HAIRMESH_BULLET_MATH)
    add_executable(bench_sim ${CMAKE_CURRENT_LIST_DIR}/../bench_sim.cpp)
    target_link_libraries(bench_sim PRIVATE hairmesh hairmesh_fixtures TBB::tbb
        ${HAIRMESH_BULLET_DYNAMICS} ${HAIRMESH_BULLET_COLLISION} ${HAIRMESH_BULLET_MATH})
    target_include_directories(bench_sim SYSTEM PRIVATE ${HAIRMESH_BULLET_INCLUDE})
    target_include_directories(bench_sim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/..)
    target_compile_definitions(bench_sim PRIVATE BT_USE_DOUBLE_PRECISION)
else()
    message(STATUS "bench_sim: Bullet (libbullet-dev) not found; the benchmark is not built "
                   "(scripts/bench.sh installs it)")
endif()
