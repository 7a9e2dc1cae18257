# SPDX-License-Identifier: Apache-2.0
# capi:modeling: the modeler's C API (hairmesh_modeling.h) from strict C99.
add_executable(test_capi_modeling_c ${CMAKE_CURRENT_LIST_DIR}/test_capi_modeling.c)
set_target_properties(test_capi_modeling_c PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(test_capi_modeling_c PRIVATE -Wall -Wextra -pedantic-errors -Werror)
endif()
target_link_libraries(test_capi_modeling_c PRIVATE hairmesh m)
if(HAIRMESH_SANITIZE AND CMAKE_C_COMPILER_ID MATCHES "Clang")
    # Linked by the C++ driver on the instrumented library, as capi:c_api (tests/capi).
    set_target_properties(test_capi_modeling_c PROPERTIES LINKER_LANGUAGE CXX)
endif()
add_test(NAME capi:modeling COMMAND test_capi_modeling_c)
set_tests_properties(capi:modeling PROPERTIES TIMEOUT 60)
