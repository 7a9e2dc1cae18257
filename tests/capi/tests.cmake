# SPDX-License-Identifier: Apache-2.0
# C API and plugin tests (docs/c-api.md, docs/plugins.md):
# - test_capi_c: tests/test_capi.c compiled as strict C99, walking every entry point and error path;
# - capi:exports: the library's dynamic symbols are only hm* and hairmesh:: (nm -D);
# - plugin-loader fixtures (fixtures/fixture.c, one variant each) for test_capi_c and test_plugin;
# - capi:sanitizers: test_capi_c again in a separate ASan+UBSan build (sanitize.cmake).
set(HM_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugin-fixtures)
set(HM_PLUGIN_DIR ${HAIRMESH_PLUGIN_OUTPUT_DIRECTORY})
set(HM_FIXTURES good:a_good nosymbol:nosymbol abi:abi duplicate:dup initfail:initfail size:size)
set(HM_FIXTURE_TARGETS)
foreach(entry ${HM_FIXTURES})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 kind)
    list(GET parts 1 file)
    string(TOUPPER ${kind} KIND)
    add_library(hm_fixture_${kind} MODULE ${CMAKE_CURRENT_LIST_DIR}/fixtures/fixture.c)
    target_compile_definitions(hm_fixture_${kind} PRIVATE FIXTURE_${KIND})
    # The SDK header only: fixtures are plain C plugins like a third party would write.
    target_include_directories(hm_fixture_${kind} PRIVATE ${PROJECT_SOURCE_DIR}/libhairmesh/include)
    set_target_properties(hm_fixture_${kind} PROPERTIES
        PREFIX "" OUTPUT_NAME fixture_${file}
        LIBRARY_OUTPUT_DIRECTORY ${HM_FIXTURE_DIR}
        C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
        C_VISIBILITY_PRESET hidden)
    list(APPEND HM_FIXTURE_TARGETS hm_fixture_${kind})
endforeach()

add_executable(test_capi_c ${PROJECT_SOURCE_DIR}/tests/test_capi.c)
set_target_properties(test_capi_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(test_capi_c PRIVATE -Wall -Wextra -pedantic-errors -Werror)
endif()
target_link_libraries(test_capi_c PRIVATE hairmesh m)
if(HAIRMESH_SANITIZE AND CMAKE_C_COMPILER_ID MATCHES "Clang")
    # On the instrumented C++ library the C program is linked by the C++ driver, which adds the
    # C++ halves of the sanitizer runtimes and libstdc++. The source stays C99.
    set_target_properties(test_capi_c PROPERTIES LINKER_LANGUAGE CXX)
endif()
# The plugins of this build (the registry hairmesh_add_plugin() fills; the POV-Ray one today).
get_property(HM_PLUGIN_TARGETS GLOBAL PROPERTY HAIRMESH_PLUGIN_TARGETS)
add_dependencies(test_capi_c ${HM_FIXTURE_TARGETS} ${HM_PLUGIN_TARGETS})
add_test(NAME capi:c_api
    COMMAND test_capi_c ${HAIRMESH_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/tmp ${HM_FIXTURE_DIR} ${HM_PLUGIN_DIR})
set_tests_properties(capi:c_api PROPERTIES TIMEOUT 120)

add_test(NAME capi:exports
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:hairmesh> -DNM=${CMAKE_NM}
            -DHEADER=${PROJECT_SOURCE_DIR}/libhairmesh/include/hairmesh/hairmesh.h
            -P ${CMAKE_CURRENT_LIST_DIR}/check_exports.cmake)

foreach(t test_plugin test_povray test_exchange_plugins)
    if(TARGET ${t})
        target_compile_definitions(${t} PRIVATE
            HM_FIXTURE_DIR="${HM_FIXTURE_DIR}" HM_PLUGIN_DIR="${HM_PLUGIN_DIR}" HM_POVRAY="/usr/bin/povray")
        add_dependencies(${t} ${HM_FIXTURE_TARGETS} ${HM_PLUGIN_TARGETS})
    endif()
endforeach()

# ASan + UBSan (sanitize.cmake): a small separate build (sanitize/CMakeLists.txt) of the C
# boundary instrumented (C API, plugin loader, POV-Ray plugin, fixtures, test_capi.c) over the
# regular library, for a GCC-only machine: opt-in (HAIRMESH_CAPI_SANITIZE_TEST=ON), about a
# minute on 2 cores. CI instead runs the whole library instrumented, the clang-14 tree of
# scripts/build-clang.sh (HAIRMESH_SANITIZE=ON), where every test, test_capi_c included, runs
# under the sanitizers. Skip with HAIRMESH_SKIP_SANITIZE=1.
option(HAIRMESH_CAPI_SANITIZE_TEST "Register capi:sanitizers (a small ASan build of the C API)" OFF)
if(HAIRMESH_CAPI_SANITIZE_TEST AND NOT HAIRMESH_SANITIZE AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    # The small build compiles the registry's plugins again: "name=src,src|name=src" (no ';',
    # which add_test would split).
    set(HM_SANITIZE_PLUGINS "")
    foreach(t ${HM_PLUGIN_TARGETS})
        get_target_property(name ${t} OUTPUT_NAME)
        get_target_property(sources ${t} HAIRMESH_PLUGIN_SOURCES)
        string(REPLACE ";" "," sources "${sources}")
        list(APPEND HM_SANITIZE_PLUGINS "${name}=${sources}")
    endforeach()
    string(REPLACE ";" "|" HM_SANITIZE_PLUGINS "${HM_SANITIZE_PLUGINS}")
    add_test(NAME capi:sanitizers
        COMMAND ${CMAKE_COMMAND}
            -DSOURCE=${PROJECT_SOURCE_DIR} -DBINARY=${PROJECT_BINARY_DIR}/capi-sanitize
            -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
            -DLIBRARY=$<TARGET_FILE:hairmesh> -DGENERATED_INCLUDE=${PROJECT_BINARY_DIR}/libhairmesh/include
            -DDATA=${HAIRMESH_TEST_DATA} -DTMP=${CMAKE_CURRENT_BINARY_DIR}/tmp
            -DPLUGINS=${HM_SANITIZE_PLUGINS}
            -P ${CMAKE_CURRENT_LIST_DIR}/sanitize.cmake)
    set_tests_properties(capi:sanitizers PROPERTIES TIMEOUT 1800)
endif()

# Each per-topic header of hairmesh.h compiles alone as strict C99 (it includes what it needs).
file(GLOB HM_C_API_PARTS ${PROJECT_SOURCE_DIR}/libhairmesh/include/hairmesh/hairmesh_*.h)
set(HM_C_API_PART_SOURCES "")
foreach(part ${HM_C_API_PARTS})
    get_filename_component(name ${part} NAME_WE)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/c-api-parts/${name}.c)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include <hairmesh/${name}.h>\nint ${name}_alone(void);\nint ${name}_alone(void) { return 0; }\n")
    list(APPEND HM_C_API_PART_SOURCES ${src})
endforeach()
add_library(capi_parts_c99 OBJECT ${HM_C_API_PART_SOURCES})
target_link_libraries(capi_parts_c99 PRIVATE hairmesh)
set_target_properties(capi_parts_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(capi_parts_c99 PRIVATE -Wall -Wextra -pedantic-errors -Werror)
endif()
add_dependencies(test_capi_c capi_parts_c99)
