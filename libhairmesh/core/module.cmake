# SPDX-License-Identifier: Apache-2.0
# The hair mesh (paper 3.1): the private structure-of-arrays core, validate(), classification,
# Face Extrude.
hairmesh_module(core
    SOURCES mesh.cpp validate.cpp classify.cpp extrude.cpp hash.cpp
    DEPENDS util geometry
    HEADERS mesh.hpp)
