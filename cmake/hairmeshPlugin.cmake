# SPDX-License-Identifier: Apache-2.0
# hairmesh_add_plugin(): an exporter plugin built against the plugin SDK alone (docs/plugins.md).
# The same function serves this repository (plugins/) and third parties after
# find_package(hairmesh), whose package config includes this file. Every target it makes is
# appended to the global property HAIRMESH_PLUGIN_TARGETS: the registry of plugins that packaging
# (python/CMakeLists.txt) and the tests read instead of naming plugins by hand.
#
#   hairmesh_add_plugin(<target> SOURCES <file>... [OUTPUT_NAME <name>]
#                       [OUTPUT_DIRECTORY <dir>] [INSTALL_DESTINATION <dir> | NO_INSTALL])
#
# It makes <name>.so (default <name>: the target), a MODULE library with hidden visibility that
# exports hmPluginEntry alone (hairmeshPlugin.map) and links hairmesh::plugin_sdk, not
# libhairmesh. OUTPUT_DIRECTORY defaults to HAIRMESH_PLUGIN_OUTPUT_DIRECTORY when that is set;
# INSTALL_DESTINATION to ${CMAKE_INSTALL_LIBDIR}/hairmesh/plugins, the folder libhairmesh
# searches next to itself.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(hairmesh_add_plugin target)
    cmake_parse_arguments(PARSE_ARGV 1 arg "NO_INSTALL"
                          "OUTPUT_NAME;OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES")
    if(arg_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "hairmesh_add_plugin(${target}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
    endif()
    if(NOT arg_SOURCES)
        message(FATAL_ERROR "hairmesh_add_plugin(${target}): SOURCES is required")
    endif()
    if(NOT TARGET hairmesh::plugin_sdk)
        message(FATAL_ERROR "hairmesh_add_plugin(${target}): hairmesh::plugin_sdk is not defined "
                            "(find_package(hairmesh) first)")
    endif()
    if(NOT arg_OUTPUT_NAME)
        set(arg_OUTPUT_NAME ${target})
    endif()
    if(NOT arg_OUTPUT_DIRECTORY AND HAIRMESH_PLUGIN_OUTPUT_DIRECTORY)
        set(arg_OUTPUT_DIRECTORY ${HAIRMESH_PLUGIN_OUTPUT_DIRECTORY})
    endif()
    if(NOT arg_INSTALL_DESTINATION)
        set(arg_INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/hairmesh/plugins)
    endif()

    add_library(${target} MODULE ${arg_SOURCES})
    target_link_libraries(${target} PRIVATE hairmesh::plugin_sdk)
    set_target_properties(${target} PROPERTIES
        PREFIX ""
        OUTPUT_NAME ${arg_OUTPUT_NAME}
        CXX_VISIBILITY_PRESET hidden
        C_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON)
    if(arg_OUTPUT_DIRECTORY)
        set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${arg_OUTPUT_DIRECTORY})
    endif()
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(${target} PRIVATE -Wall -Wextra)
    endif()
    if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
        set(map ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/hairmeshPlugin.map)
        target_link_options(${target} PRIVATE "LINKER:--version-script=${map}")
        set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
    endif()
    if(NOT arg_NO_INSTALL)
        install(TARGETS ${target} LIBRARY DESTINATION ${arg_INSTALL_DESTINATION})
    endif()

    # The registry, with each plugin's sources as absolute paths for builds that compile the
    # plugins again on their own (the sanitizer test).
    set(sources "")
    foreach(src ${arg_SOURCES})
        get_filename_component(src ${src} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
        list(APPEND sources ${src})
    endforeach()
    set_property(TARGET ${target} PROPERTY HAIRMESH_PLUGIN_SOURCES ${sources})
    set_property(GLOBAL APPEND PROPERTY HAIRMESH_PLUGIN_TARGETS ${target})
endfunction()
