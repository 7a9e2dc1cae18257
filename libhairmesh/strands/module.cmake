# SPDX-License-Identifier: Apache-2.0
# Root sampling and strand synthesis (paper 3.1).
hairmesh_module(strands
    SOURCES lod.cpp sampling.cpp synthesis.cpp
    DEPENDS util geometry core
    HEADERS strands.hpp
    LINK TBB::tbb)
# The lane-group kernel (synthesis.cpp) vectorises only without errno (sqrt) and without
# trapping math, neither of which changes a value; it keeps the scalar code's bits on every
# instruction set only without contraction into FMA. Its 64-byte vector types never cross a
# call (every kernel is inlined), so GCC's note on their ABI is silenced.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/synthesis.cpp
        PROPERTIES COMPILE_OPTIONS
        "-fno-math-errno;-fno-trapping-math;-ffp-contract=off;-Wno-psabi")
endif()
