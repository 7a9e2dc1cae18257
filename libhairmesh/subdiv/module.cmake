# Subdivision: the only module that includes OpenSubdiv (cmake/FindOpenSubdiv.cmake).
find_package(OpenSubdiv REQUIRED)
target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/assemble.cpp
    ${CMAKE_CURRENT_LIST_DIR}/base_topology.cpp
    ${CMAKE_CURRENT_LIST_DIR}/level.cpp
    ${CMAKE_CURRENT_LIST_DIR}/maps.cpp
    ${CMAKE_CURRENT_LIST_DIR}/memory.cpp
    ${CMAKE_CURRENT_LIST_DIR}/numbering.cpp
    ${CMAKE_CURRENT_LIST_DIR}/positions.cpp
    ${CMAKE_CURRENT_LIST_DIR}/refiner.cpp
    ${CMAKE_CURRENT_LIST_DIR}/replay.cpp
    ${CMAKE_CURRENT_LIST_DIR}/runs.cpp
    ${CMAKE_CURRENT_LIST_DIR}/subdivide.cpp)
target_link_libraries(hairmesh PRIVATE OpenSubdiv::osdCPU)
