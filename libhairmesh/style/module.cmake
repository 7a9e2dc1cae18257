target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/json.cpp
    ${CMAKE_CURRENT_LIST_DIR}/frame.cpp
    ${CMAKE_CURRENT_LIST_DIR}/style.cpp
    ${CMAKE_CURRENT_LIST_DIR}/style_json.cpp
    ${CMAKE_CURRENT_LIST_DIR}/wisps.cpp)
