# Subdivision: the only module that includes OpenSubdiv (cmake/FindOpenSubdiv.cmake).
find_package(OpenSubdiv REQUIRED)
hairmesh_module(subdiv
    SOURCES subdivide.cpp
    DEPENDS util geometry core topology
    HEADERS subdiv.hpp
    LINK OpenSubdiv::osdCPU TBB::tbb
    EXTERNAL opensubdiv/)
