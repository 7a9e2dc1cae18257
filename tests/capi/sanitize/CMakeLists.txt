# SPDX-License-Identifier: Apache-2.0
# The small ASan + UBSan build of the capi:sanitizers test (see ../sanitize.cmake). It compiles the
# C boundary instrumented: the C API (libhairmesh/capi), the plugin loader and built-in exporters
# (libhairmesh/plugin), the bundled plugins, the loader fixtures and tests/test_capi.c. They are
# linked into libhmcapi_asan.so, which the test loads before the regular libhairmesh.so, so its
# hm* definitions win; the C++ core they call is the regular build (covered by its own tests, its
# heap use still checked through ASan's malloc interposition).
cmake_minimum_required(VERSION 3.20)
project(hairmesh_capi_sanitize LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
find_package(glm REQUIRED)

set(SRC ${HAIRMESH_SOURCE})
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(${SAN} -O1 -g)
add_link_options(-fsanitize=address,undefined)

add_library(hairmesh_regular SHARED IMPORTED)
set_target_properties(hairmesh_regular PROPERTIES IMPORTED_LOCATION ${HAIRMESH_LIBRARY})

file(GLOB capi_sources ${SRC}/libhairmesh/capi/*.cpp ${SRC}/libhairmesh/plugin/*.cpp)
add_library(hmcapi_asan SHARED ${capi_sources})
target_include_directories(hmcapi_asan PRIVATE ${SRC}/libhairmesh/include ${HAIRMESH_GENERATED_INCLUDE}
                                              ${SRC}/libhairmesh)
target_compile_definitions(hmcapi_asan PRIVATE HAIRMESH_BUILDING HAIRMESH_INSTALL_PLUGIN_DIR="/nonexistent")
target_link_libraries(hmcapi_asan PRIVATE hairmesh_regular glm::glm ${CMAKE_DL_LIBS})
set_target_properties(hmcapi_asan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The outer build's plugin registry (HAIRMESH_PLUGIN_TARGETS), as "name=src,src|name=src".
set(PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
string(REPLACE "|" ";" plugins "${HAIRMESH_PLUGINS}")
foreach(entry ${plugins})
    string(REGEX REPLACE "=.*" "" name "${entry}")
    string(REGEX REPLACE "^[^=]*=" "" sources "${entry}")
    string(REPLACE "," ";" sources "${sources}")
    add_library(plugin_${name} MODULE ${sources})
    target_include_directories(plugin_${name} PRIVATE ${SRC}/libhairmesh/include)
    set_target_properties(plugin_${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
        LIBRARY_OUTPUT_DIRECTORY ${PLUGIN_DIR})
endforeach()

set(FIXTURE_DIR ${CMAKE_BINARY_DIR}/fixtures)
foreach(entry good:a_good nosymbol:nosymbol abi:abi duplicate:dup initfail:initfail size:size)
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 kind)
    list(GET parts 1 file)
    string(TOUPPER ${kind} KIND)
    add_library(fixture_${kind} MODULE ${SRC}/tests/capi/fixtures/fixture.c)
    target_compile_definitions(fixture_${kind} PRIVATE FIXTURE_${KIND})
    target_include_directories(fixture_${kind} PRIVATE ${SRC}/libhairmesh/include)
    set_target_properties(fixture_${kind} PROPERTIES PREFIX "" OUTPUT_NAME fixture_${file}
        LIBRARY_OUTPUT_DIRECTORY ${FIXTURE_DIR} C_STANDARD 99 C_VISIBILITY_PRESET hidden)
endforeach()

add_executable(test_capi_c ${SRC}/tests/test_capi.c)
set_target_properties(test_capi_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(test_capi_c PRIVATE ${SRC}/libhairmesh/include ${HAIRMESH_GENERATED_INCLUDE})
# Order matters: the instrumented hm* come first in the search order.
target_link_libraries(test_capi_c PRIVATE hmcapi_asan hairmesh_regular m)
target_link_options(test_capi_c PRIVATE -Wl,--no-as-needed)
# The C API objects are C++ (UBSan's vptr checks): with clang the C program is linked by the
# C++ driver, which adds the C++ halves of the sanitizer runtimes and libstdc++ (GCC's C driver
# already does with -fsanitize=undefined). The source stays C99.
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
    set_target_properties(test_capi_c PROPERTIES LINKER_LANGUAGE CXX)
endif()
