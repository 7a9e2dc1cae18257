# SPDX-License-Identifier: Apache-2.0
# capi:sanitizers: builds test_capi_c with -fsanitize=address,undefined in its own folder and runs
# the C API walk there; any sanitizer report fails the test. See tests.cmake.
if(DEFINED ENV{HAIRMESH_SKIP_SANITIZE})
    message(STATUS "HAIRMESH_SKIP_SANITIZE is set: skipped")
    return()
endif()
set(jobs 2)
if(DEFINED ENV{JOBS})
    set(jobs $ENV{JOBS})
endif()
set(dir ${BINARY}/small)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/capi/sanitize -B ${dir} -G ${GENERATOR}
        -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
        -DHAIRMESH_SOURCE=${SOURCE} -DHAIRMESH_LIBRARY=${LIBRARY} -DHAIRMESH_GENERATED_INCLUDE=${GENERATED_INCLUDE}
        -DHAIRMESH_PLUGINS=${PLUGINS}
    RESULT_VARIABLE rc)
set(fixtures ${dir}/fixtures)
set(plugins ${dir}/plugins)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the sanitizer build in ${dir} failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} -j ${jobs} --target test_capi_c RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the sanitizer build in ${dir} failed")
endif()
# Plugins and fixtures are loaded at run time: build them too.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} -j ${jobs} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the sanitizer plugins in ${dir} failed")
endif()
set(ENV{ASAN_OPTIONS} "detect_leaks=1:halt_on_error=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
execute_process(COMMAND ${dir}/bin/test_capi_c ${DATA} ${TMP} ${fixtures} ${plugins}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "test_capi_c under ASan+UBSan failed (exit ${rc})")
endif()
if(err MATCHES "runtime error|AddressSanitizer|LeakSanitizer")
    message(FATAL_ERROR "sanitizer reports in test_capi_c")
endif()
