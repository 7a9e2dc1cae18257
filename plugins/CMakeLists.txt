# Bundled plugins. Each one is built against the plugin SDK alone: the only header it can see is a
# copy of hairmesh_plugin.h, and it does not link libhairmesh. Built plugins land in
# build/lib/hairmesh/plugins (where the library looks, next to itself) and install into
# ${CMAKE_INSTALL_LIBDIR}/hairmesh/plugins.
set(HAIRMESH_PLUGIN_SDK_DIR ${CMAKE_CURRENT_BINARY_DIR}/sdk)
configure_file(${PROJECT_SOURCE_DIR}/libhairmesh/include/hairmesh/hairmesh_plugin.h
               ${HAIRMESH_PLUGIN_SDK_DIR}/hairmesh/hairmesh_plugin.h COPYONLY)
set(HAIRMESH_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/hairmesh/plugins)

function(hairmesh_add_plugin target output)
    add_library(${target} MODULE ${ARGN})
    target_include_directories(${target} PRIVATE ${HAIRMESH_PLUGIN_SDK_DIR})
    set_target_properties(${target} PROPERTIES
        PREFIX ""
        OUTPUT_NAME ${output}
        LIBRARY_OUTPUT_DIRECTORY ${HAIRMESH_PLUGIN_OUTPUT_DIR}
        CXX_VISIBILITY_PRESET hidden
        C_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(${target} PRIVATE -Wall -Wextra)
    endif()
    if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
        target_link_options(${target} PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_FUNCTION_LIST_DIR}/plugin.map")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hairmesh/plugins)
    # The CLI finds plugins at run time; build them with it so 'hairmesh grow -o x.pov' works.
    add_dependencies(hairmesh_cli ${target})
endfunction()

add_subdirectory(povray)
