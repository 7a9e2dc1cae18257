# Subdivision: the only module that includes OpenSubdiv (cmake/FindOpenSubdiv.cmake).
find_package(OpenSubdiv REQUIRED)
target_sources(hairmesh PRIVATE ${CMAKE_CURRENT_LIST_DIR}/subdivide.cpp)
target_link_libraries(hairmesh PRIVATE OpenSubdiv::osdCPU)
