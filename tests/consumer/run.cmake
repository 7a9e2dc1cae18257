# SPDX-License-Identifier: Apache-2.0
# ctest driver: install the build into a fresh prefix, then configure, build and run the consumer.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix RESULT_VARIABLE r OUTPUT_QUIET)
if(r)
    message(FATAL_ERROR "install failed: ${r}")
endif()
# The build's compilers; against the ASan+UBSan library (HAIRMESH_SANITIZE) the consumer links
# the sanitizer runtimes too.
set(extra)
if(SANITIZE)
    # The C consumer needs UBSan's C++ half and libstdc++ (clang's C driver adds neither).
    set(extra "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined -fsanitize-link-c++-runtime -Wl,--push-state,--no-as-needed -lstdc++ -Wl,--pop-state"
              "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined"
              "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -G Ninja -DCMAKE_PREFIX_PATH=${WORK}/prefix
                        -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${extra}
                RESULT_VARIABLE r)
if(r)
    message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build RESULT_VARIABLE r)
if(r)
    message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${WORK}/build/consumer RESULT_VARIABLE r)
if(r)
    message(FATAL_ERROR "the consumer failed: ${r}")
endif()
execute_process(COMMAND ${WORK}/build/consumer_c ${WORK}/build/plugins/xyz.so ${WORK}/points.xyz
                RESULT_VARIABLE r)
if(r)
    message(FATAL_ERROR "the C consumer with its SDK plugin failed: ${r}")
endif()
