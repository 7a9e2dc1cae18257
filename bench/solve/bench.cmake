# SPDX-License-Identifier: Apache-2.0
# bench_solve measures against Eigen's ConjugateGradient (OpenMP-parallel sparse products) and
# SimplicialLDLT. Without OpenMP (clang without libomp) Eigen's products run on one thread and
# the benchmark says so in its header line; the hairmesh side is unchanged.
find_package(Eigen3 REQUIRED)
find_package(OpenMP COMPONENTS CXX)
target_link_libraries(bench_solve PRIVATE Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
    target_link_libraries(bench_solve PRIVATE OpenMP::OpenMP_CXX)
else()
    message(STATUS "bench_solve: no OpenMP for ${CMAKE_CXX_COMPILER_ID}; Eigen's products run on one thread")
endif()
