# SPDX-License-Identifier: Apache-2.0
# Root sampling and strand synthesis (paper 3.1).
hairmesh_module(strands
    SOURCES sampling.cpp synthesis.cpp
    DEPENDS util geometry core
    HEADERS strands.hpp
    LINK TBB::tbb)
