# Topological operations of paper section 3.2 (topology.hpp); subdivision lives in subdiv/.
target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/common.cpp
    ${CMAKE_CURRENT_LIST_DIR}/extrude_delete.cpp
    ${CMAKE_CURRENT_LIST_DIR}/layers.cpp
    ${CMAKE_CURRENT_LIST_DIR}/separate.cpp
    ${CMAKE_CURRENT_LIST_DIR}/weld.cpp
    ${CMAKE_CURRENT_LIST_DIR}/divide.cpp)
