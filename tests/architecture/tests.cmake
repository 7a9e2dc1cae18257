# SPDX-License-Identifier: Apache-2.0
# The module graph (docs/architecture.md): every #include of the tree against the graph the
# module.cmake files declare, and the checker itself against a tree with planted violations.
add_test(NAME architecture:module-graph
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.cmake
                 -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/check_module_graph.cmake)
add_test(NAME architecture:checker-catches-violations
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_LIST_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_bad_tree.cmake)
add_test(NAME architecture:sources
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/check_sources.cmake)
