# SPDX-License-Identifier: Apache-2.0
# Volumes (issue 15): density of strands and meshes, shadow volumes, signed distance of a body
# mesh. The only module that includes OpenVDB; its public header (volume.hpp) has no OpenVDB
# type. Debian ships FindOpenVDB.cmake in the multiarch cmake/OpenVDB folder, not a config.
if(NOT OpenVDB_FOUND)
    foreach(dir ${CMAKE_LIBRARY_ARCHITECTURE} "")
        list(APPEND CMAKE_MODULE_PATH /usr/lib/${dir}/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
    endforeach()
    find_package(OpenVDB REQUIRED)
endif()
hairmesh_module(volume
    SOURCES density.cpp grid.cpp shadow.cpp sdf.cpp
    DEPENDS util geometry core strands io
    HEADERS volume.hpp
    LINK OpenVDB::openvdb TBB::tbb
    EXTERNAL openvdb/)
