# SPDX-License-Identifier: Apache-2.0
# Topological operations of paper section 3.2 (topology.hpp); subdivision lives in subdiv/.
hairmesh_module(topology
    SOURCES common.cpp extrude_delete.cpp layers.cpp separate.cpp weld.cpp divide.cpp script.cpp
    DEPENDS util geometry core
    HEADERS topology.hpp)
