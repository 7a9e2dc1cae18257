# SPDX-License-Identifier: Apache-2.0
# Internal vertex placement (paper 3.3): assembly, block PCG, public API.
hairmesh_module(solve
    SOURCES assemble.cpp layers.cpp pcg.cpp solve.cpp
    DEPENDS util geometry core
    HEADERS solve.hpp
    LINK TBB::tbb)
# The kernels must give the same bits on the SSE2 and AVX2 paths: no FMA contraction.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/layers.cpp ${CMAKE_CURRENT_LIST_DIR}/pcg.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
