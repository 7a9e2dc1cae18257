# The library: one folder per concern. Each folder lists its sources in module.cmake, so adding
# a concern never edits this file; a folder that needs a heavy dependency links it there alone.
add_library(hairmesh SHARED)
add_library(hairmesh::hairmesh ALIAS hairmesh)

configure_file(include/hairmesh/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/hairmesh/version.h @ONLY)

target_include_directories(hairmesh
    PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE
        ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hairmesh PRIVATE HAIRMESH_BUILDING)
target_link_libraries(hairmesh PUBLIC glm::glm PRIVATE TBB::tbb Threads::Threads)
set_target_properties(hairmesh PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    EXPORT_NAME hairmesh)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(hairmesh PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()
# Export only the C API (hm*) and the C++ API (hairmesh::); SONAME is libhairmesh.so.MAJOR.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(hairmesh PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/hairmesh.map")
    set_property(TARGET hairmesh APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/hairmesh.map)
endif()

file(GLOB HAIRMESH_MODULES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/module.cmake)
list(SORT HAIRMESH_MODULES)
foreach(module ${HAIRMESH_MODULES})
    include(${module})
endforeach()

# The CLI: build/bin/hairmesh.
file(GLOB HAIRMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(hairmesh_cli ${HAIRMESH_CLI_SOURCES})
target_include_directories(hairmesh_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(hairmesh_cli PROPERTIES OUTPUT_NAME hairmesh)
target_link_libraries(hairmesh_cli PRIVATE hairmesh)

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
