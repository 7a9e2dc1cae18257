target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/mesh.cpp
    ${CMAKE_CURRENT_LIST_DIR}/validate.cpp
    ${CMAKE_CURRENT_LIST_DIR}/classify.cpp
    ${CMAKE_CURRENT_LIST_DIR}/extrude.cpp
    ${CMAKE_CURRENT_LIST_DIR}/hash.cpp)
