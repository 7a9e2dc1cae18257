# SPDX-License-Identifier: Apache-2.0
# test_volume computes its transmittance reference with OpenVDB's own sampler and reads our
# files back with OpenVDB: the test (never the library outside volume/) links OpenVDB.
if(NOT TARGET OpenVDB::openvdb)
    foreach(dir ${CMAKE_LIBRARY_ARCHITECTURE} "")
        list(APPEND CMAKE_MODULE_PATH /usr/lib/${dir}/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
    endforeach()
    find_package(OpenVDB REQUIRED)
endif()
target_link_libraries(test_volume PRIVATE OpenVDB::openvdb)
if(HAIRMESH_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(test_volume PRIVATE
        -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitize-ignore.txt)
endif()
