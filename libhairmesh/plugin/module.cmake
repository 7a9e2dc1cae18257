# Exporter registry and plugin loader (dlopen), plus the built-in .hair and .hmesh exporters.
target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/registry.cpp
    ${CMAKE_CURRENT_LIST_DIR}/builtin.cpp)
target_link_libraries(hairmesh PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(hairmesh PRIVATE
    HAIRMESH_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/hairmesh/plugins")
