# bench_solve measures against Eigen's ConjugateGradient (OpenMP-parallel sparse products) and
# SimplicialLDLT.
find_package(Eigen3 REQUIRED)
find_package(OpenMP REQUIRED)
target_link_libraries(bench_solve PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
