# SPDX-License-Identifier: Apache-2.0
# A tiny project that uses an installed libhairmesh through find_package (run by
# tests/cli/tests.cmake against a fresh install tree): the C++ API, the C API (its umbrella and
# per-topic headers, as C99) and a third-party plugin made with the exported plugin SDK.
cmake_minimum_required(VERSION 3.20)
project(hairmesh_consumer C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hairmesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hairmesh::hairmesh)

add_executable(consumer_c main.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(consumer_c PRIVATE hairmesh::hairmesh)

hairmesh_add_plugin(consumer_xyz SOURCES xyz_plugin.cpp OUTPUT_NAME xyz
                    OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins NO_INSTALL)
get_property(registry GLOBAL PROPERTY HAIRMESH_PLUGIN_TARGETS)
if(NOT registry STREQUAL "consumer_xyz")
    message(FATAL_ERROR "the plugin registry holds '${registry}', not consumer_xyz")
endif()
