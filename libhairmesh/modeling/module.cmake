# SPDX-License-Identifier: Apache-2.0
# The modeler's tools (docs/modeling.md): selections, soft transforms with the internal vertices
# re-solved (paper 3.3), extrude along a path, mirror modeling, keep-out, scalp checks.
hairmesh_module(modeling
    SOURCES select.cpp falloff.cpp transform.cpp path.cpp scalp.cpp
    DEPENDS util geometry core topology solve
    HEADERS select.hpp modeling.hpp scalp.hpp)
