# SPDX-License-Identifier: Apache-2.0
# Threads, counter-based random numbers, SIMD dispatch: the bottom of the graph.
hairmesh_module(util
    SOURCES memory.cpp read_file.cpp threads.cpp
    HEADERS threads.hpp buffer.hpp
    LINK TBB::tbb Threads::Threads)
