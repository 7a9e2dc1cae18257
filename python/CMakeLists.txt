# SPDX-License-Identifier: Apache-2.0
# The hairmesh Python package: a pybind11 module over libhairmesh, built by scikit-build-core
# (pip install ./python). By default the library is built from this checkout (../) and copied
# into the package; HAIRMESH_PREBUILT=<build tree> links an existing build instead (what
# scripts/test-python.sh does, so the library is not compiled twice).
cmake_minimum_required(VERSION 3.20)
project(hairmesh_python LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

get_filename_component(HAIRMESH_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
if(NOT EXISTS ${HAIRMESH_ROOT}/libhairmesh/CMakeLists.txt)
    message(FATAL_ERROR "python/ builds against the libhairmesh checkout around it (${HAIRMESH_ROOT}), "
                        "which is not there: run 'pip install ./python' in a repository checkout (pip >= 21.3 "
                        "builds in place)")
endif()
set(HAIRMESH_PREBUILT "" CACHE PATH "An existing libhairmesh build tree to link (empty: build the library)")

if(HAIRMESH_PREBUILT)
    find_package(glm REQUIRED)
    file(REAL_PATH ${HAIRMESH_PREBUILT}/lib/libhairmesh.so HAIRMESH_LIBRARY_FILE)
    if(NOT EXISTS ${HAIRMESH_LIBRARY_FILE} OR NOT EXISTS ${HAIRMESH_PREBUILT}/libhairmesh/include/hairmesh/version.h)
        message(FATAL_ERROR "HAIRMESH_PREBUILT=${HAIRMESH_PREBUILT} is not a built libhairmesh tree")
    endif()
    add_library(hairmesh SHARED IMPORTED)
    set_target_properties(hairmesh PROPERTIES
        IMPORTED_LOCATION ${HAIRMESH_LIBRARY_FILE}
        IMPORTED_SONAME libhairmesh.so.0
        INTERFACE_INCLUDE_DIRECTORIES "${HAIRMESH_ROOT}/libhairmesh/include;${HAIRMESH_PREBUILT}/libhairmesh/include"
        INTERFACE_LINK_LIBRARIES glm::glm)
    set(HAIRMESH_PLUGIN_FILES "")
    if(EXISTS ${HAIRMESH_PREBUILT}/lib/hairmesh/plugins)
        file(GLOB HAIRMESH_PLUGIN_FILES ${HAIRMESH_PREBUILT}/lib/hairmesh/plugins/*.so)
    endif()
    install(FILES ${HAIRMESH_LIBRARY_FILE} DESTINATION hairmesh RENAME libhairmesh.so.0 COMPONENT python)
    if(HAIRMESH_PLUGIN_FILES)
        install(FILES ${HAIRMESH_PLUGIN_FILES} DESTINATION hairmesh/hairmesh/plugins COMPONENT python)
    endif()
else()
    set(HAIRMESH_BUILD_TESTS OFF CACHE BOOL "" FORCE)
    set(HAIRMESH_BUILD_BENCH OFF CACHE BOOL "" FORCE)
    add_subdirectory(${HAIRMESH_ROOT} hairmesh-build EXCLUDE_FROM_ALL)
    install(FILES $<TARGET_FILE:hairmesh> DESTINATION hairmesh RENAME libhairmesh.so.0 COMPONENT python)
    # The plugins the library's build defines (the registry hairmesh_add_plugin() fills) go to
    # the folder the library searches next to itself: <libdir>/hairmesh/plugins.
    get_property(HAIRMESH_PLUGIN_TARGETS GLOBAL PROPERTY HAIRMESH_PLUGIN_TARGETS)
    foreach(plugin ${HAIRMESH_PLUGIN_TARGETS})
        install(FILES $<TARGET_FILE:${plugin}> DESTINATION hairmesh/hairmesh/plugins COMPONENT python)
    endforeach()
endif()

file(GLOB HAIRMESH_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_hairmesh MODULE ${HAIRMESH_PY_SOURCES})
# Only the public headers: the bindings are a client of the installed API.
target_include_directories(_hairmesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_hairmesh PRIVATE hairmesh)
if(NOT HAIRMESH_PREBUILT AND HAIRMESH_PLUGIN_TARGETS)
    add_dependencies(_hairmesh ${HAIRMESH_PLUGIN_TARGETS})
endif()

set_target_properties(_hairmesh PROPERTIES INSTALL_RPATH "$ORIGIN" BUILD_WITH_INSTALL_RPATH OFF)
install(TARGETS _hairmesh LIBRARY DESTINATION hairmesh COMPONENT python)
