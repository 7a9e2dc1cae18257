# SPDX-License-Identifier: Apache-2.0
# bench_volume runs OpenVDB's own point rasterisers as peers, so it links OpenVDB.
if(NOT TARGET OpenVDB::openvdb)
    foreach(dir ${CMAKE_LIBRARY_ARCHITECTURE} "")
        list(APPEND CMAKE_MODULE_PATH /usr/lib/${dir}/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
    endforeach()
    find_package(OpenVDB REQUIRED)
endif()
target_link_libraries(bench_volume PRIVATE OpenVDB::openvdb)
target_compile_definitions(bench_volume PRIVATE
    HAIRMESH_BENCH_DATA="${PROJECT_SOURCE_DIR}/examples/data")
