target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/polygon.cpp
    ${CMAKE_CURRENT_LIST_DIR}/mvc.cpp
    ${CMAKE_CURRENT_LIST_DIR}/spline.cpp)
