# SPDX-License-Identifier: Apache-2.0
# Subdivision: the only module that includes OpenSubdiv (cmake/FindOpenSubdiv.cmake). The
# stages of one refinement level (level.cpp) live in one file per concern.
find_package(OpenSubdiv REQUIRED)
hairmesh_module(subdiv
    SOURCES assemble.cpp base_topology.cpp interpolate.cpp level.cpp maps.cpp
            numbering.cpp positions.cpp refiner.cpp runs.cpp subdivide.cpp
    DEPENDS util geometry core topology
    HEADERS subdiv.hpp
    LINK OpenSubdiv::osdCPU TBB::tbb
    EXTERNAL opensubdiv/)
