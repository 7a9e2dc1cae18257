# Builds the library, the plugins and test_capi_c with -fsanitize=address,undefined in their own
# build folder and runs the C API walk there; any report fails the test.
if(DEFINED ENV{HAIRMESH_SKIP_SANITIZE})
    message(STATUS "HAIRMESH_SKIP_SANITIZE is set: skipped")
    return()
endif()
set(flags "-O1 -g0 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G ${GENERATOR}
        -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
        "-DCMAKE_C_FLAGS_RELEASE=${flags}" "-DCMAKE_CXX_FLAGS_RELEASE=${flags}"
        "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
        "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined"
        "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined"
        -DHAIRMESH_BUILD_BENCH=OFF -DHAIRMESH_SANITIZE_INNER=ON
    RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the sanitizer build failed")
endif()
set(jobs 2)
if(DEFINED ENV{JOBS})
    set(jobs $ENV{JOBS})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY} --target test_capi_c -j ${jobs} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the sanitizer build failed")
endif()
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=0:halt_on_error=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
execute_process(COMMAND ${BINARY}/bin/test_capi_c ${DATA} ${TMP} ${BINARY}/tests/plugin-fixtures
        ${BINARY}/lib/hairmesh/plugins
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "test_capi_c under ASan+UBSan failed (exit ${rc})")
endif()
if(err MATCHES "runtime error|AddressSanitizer|LeakSanitizer")
    message(FATAL_ERROR "sanitizer reports in test_capi_c")
endif()
