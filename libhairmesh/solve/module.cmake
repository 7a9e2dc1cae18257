# Internal vertex placement (paper 3.3): assembly, block PCG, public API.
target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/assemble.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pcg.cpp
    ${CMAKE_CURRENT_LIST_DIR}/solve.cpp)
