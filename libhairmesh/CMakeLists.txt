# SPDX-License-Identifier: Apache-2.0
# The library: one folder per concern. Each folder declares itself in module.cmake with
# hairmesh_module() (cmake/HairmeshModules.cmake): an OBJECT library, the folders it may include
# and the heavy dependency it alone links. Adding a concern never edits this file.
add_library(hairmesh SHARED)
add_library(hairmesh::hairmesh ALIAS hairmesh)

configure_file(include/hairmesh/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/hairmesh/version.h @ONLY)

target_include_directories(hairmesh
    PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hairmesh PUBLIC glm::glm)
set_target_properties(hairmesh PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    EXPORT_NAME hairmesh)
# Export only the C API (hm*) and the C++ API (hairmesh::); SONAME is libhairmesh.so.MAJOR.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(hairmesh PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/hairmesh.map")
    set_property(TARGET hairmesh APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/hairmesh.map)
endif()

include(HairmeshModules)
file(GLOB HAIRMESH_MODULE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/module.cmake)
list(SORT HAIRMESH_MODULE_FILES)
foreach(module ${HAIRMESH_MODULE_FILES})
    include(${module})
endforeach()

# The CLI: build/bin/hairmesh.
file(GLOB HAIRMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(hairmesh_cli ${HAIRMESH_CLI_SOURCES})
target_include_directories(hairmesh_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(hairmesh_cli PROPERTIES OUTPUT_NAME hairmesh)
target_link_libraries(hairmesh_cli PRIVATE hairmesh)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(hairmesh_cli PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()
# The CLI and the Python bindings sit on top of the graph: public headers only.
hairmesh_graph_node(cli
    DEPENDS util geometry core topology subdiv solve strands style io plugin volume modeling sim
            render)
hairmesh_graph_node(python
    DEPENDS util geometry core topology subdiv solve strands style io plugin volume modeling sim
            render
    EXTERNAL pybind11/)
hairmesh_write_module_graph(${PROJECT_BINARY_DIR}/module_graph.cmake)

include(CMakePackageConfigHelpers)
install(TARGETS hairmesh EXPORT hairmeshTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hairmesh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hairmesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/hairmesh/version.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hairmesh)
install(EXPORT hairmeshTargets NAMESPACE hairmesh::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hairmesh)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hairmeshConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/hairmeshConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hairmesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hairmeshConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hairmeshConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hairmeshConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hairmesh)
