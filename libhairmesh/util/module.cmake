target_sources(hairmesh PRIVATE ${CMAKE_CURRENT_LIST_DIR}/threads.cpp)
