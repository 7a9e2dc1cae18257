target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/atomic_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/obj.cpp
    ${CMAKE_CURRENT_LIST_DIR}/native.cpp
    ${CMAKE_CURRENT_LIST_DIR}/hairfile.cpp)
