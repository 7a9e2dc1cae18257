# SPDX-License-Identifier: Apache-2.0
# The checker must fail on bad_tree/ and name each planted violation (and no allowed include).
execute_process(COMMAND ${CMAKE_COMMAND} -DGRAPH=${DIR}/bad_tree/graph.cmake -DROOT=${DIR}/bad_tree
                        -P ${DIR}/check_module_graph.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(text "${out}${err}")
if(rc EQUAL 0)
    message(FATAL_ERROR "the checker accepted a tree with planted violations:\n${text}")
endif()
foreach(expect
        "low/bad.cpp: includes \"high/inner.hpp\" but low does not depend on high"
        "low/bad.cpp: includes <hairmesh/all.hpp> but low does not depend on high"
        "low/bad.cpp: includes <openvdb/openvdb.h>, which only a module declaring EXTERNAL openvdb/ may"
        "plugins/p/plugin.c: a plugin includes the C++ header <hairmesh/high.hpp>"
        "plugins/p/plugin.c: includes the private header \"low/inner.hpp\""
        "public header orphan.hpp belongs to no module"
        "the declared graph has a cycle among: loopa, loopb"
        "7 violation(s)")
    string(FIND "${text}" "${expect}" at)
    if(at LESS 0)
        message(FATAL_ERROR "the checker did not report: ${expect}\nIt printed:\n${text}")
    endif()
endforeach()
if(text MATCHES "ok.cpp")
    message(FATAL_ERROR "the checker flagged an allowed include:\n${text}")
endif()
