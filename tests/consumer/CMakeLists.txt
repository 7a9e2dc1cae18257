# A tiny project that uses an installed libhairmesh through find_package (run by
# tests/cli/tests.cmake against a fresh install tree).
cmake_minimum_required(VERSION 3.20)
project(hairmesh_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hairmesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hairmesh::hairmesh)
