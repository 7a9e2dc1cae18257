# SPDX-License-Identifier: Apache-2.0
# The plugin SDK of this build (docs/plugins.md): the INTERFACE target hairmesh::plugin_sdk,
# header-only, exported with the package beside hairmesh::hairmesh, and hairmesh_add_plugin()
# (hairmeshPlugin.cmake, installed with the package config). Here its include folder holds
# copies of the SDK headers alone (hairmesh_plugin.h, plugin_sdk.hpp, hairmesh/sdk/*.hpp), so a
# bundled plugin cannot reach the rest of the library; installed, they sit with the other public
# headers.
set(sdk_source ${PROJECT_SOURCE_DIR}/libhairmesh/include)
set(HAIRMESH_PLUGIN_SDK_DIR ${PROJECT_BINARY_DIR}/plugin-sdk)
file(GLOB sdk_headers RELATIVE ${sdk_source} CONFIGURE_DEPENDS ${sdk_source}/hairmesh/sdk/*.hpp)
foreach(header hairmesh/hairmesh_plugin.h hairmesh/plugin_sdk.hpp ${sdk_headers})
    configure_file(${sdk_source}/${header} ${HAIRMESH_PLUGIN_SDK_DIR}/${header} COPYONLY)
endforeach()

add_library(hairmesh_plugin_sdk INTERFACE)
add_library(hairmesh::plugin_sdk ALIAS hairmesh_plugin_sdk)
target_include_directories(hairmesh_plugin_sdk INTERFACE
    $<BUILD_INTERFACE:${HAIRMESH_PLUGIN_SDK_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(hairmesh_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
install(TARGETS hairmesh_plugin_sdk EXPORT hairmeshTargets)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/hairmeshPlugin.cmake ${CMAKE_CURRENT_LIST_DIR}/hairmeshPlugin.map
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hairmesh)

# Plugins of this build land where the library looks, next to itself: build/lib/hairmesh/plugins.
set(HAIRMESH_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/hairmesh/plugins)
include(${CMAKE_CURRENT_LIST_DIR}/hairmeshPlugin.cmake)
