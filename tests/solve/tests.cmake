# SPDX-License-Identifier: Apache-2.0
# test_solve compares the solver with Eigen's SimplicialLDLT on the same system.
find_package(Eigen3 REQUIRED)
target_link_libraries(test_solve PRIVATE Eigen3::Eigen)
