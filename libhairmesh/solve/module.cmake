# Internal vertex placement (paper 3.3): assembly, block PCG, public API.
target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/assemble.cpp
    ${CMAKE_CURRENT_LIST_DIR}/layers.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pcg.cpp
    ${CMAKE_CURRENT_LIST_DIR}/solve.cpp)
# The kernels must give the same bits on the SSE2 and AVX2 paths: no FMA contraction.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/layers.cpp ${CMAKE_CURRENT_LIST_DIR}/pcg.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
