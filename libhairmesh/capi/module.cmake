# The C API (hairmesh.h): handles and errors (handles.cpp) and the entry points, one api_*.cpp
# per area of the C++ API, each entry point wrapped in HM_CATCH_BEGIN/END.
file(GLOB HAIRMESH_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hairmesh PRIVATE ${HAIRMESH_CAPI_SOURCES})
