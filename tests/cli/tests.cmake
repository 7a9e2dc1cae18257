# SPDX-License-Identifier: Apache-2.0
# Tests that drive whole programs: the installed package, the CLI, the example generator.
add_test(NAME consumer:find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_LIST_DIR}/../consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DSANITIZE=${HAIRMESH_SANITIZE}
                 -P ${CMAKE_CURRENT_LIST_DIR}/../consumer/run.cmake)
set_tests_properties(consumer:find_package PROPERTIES TIMEOUT 300)
