target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/sampling.cpp
    ${CMAKE_CURRENT_LIST_DIR}/synthesis.cpp)
