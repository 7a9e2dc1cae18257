# SPDX-License-Identifier: Apache-2.0
# Polygons, mean value coordinates, Catmull-Rom splines: plain functions on caller buffers.
hairmesh_module(geometry
    SOURCES polygon.cpp mvc.cpp spline.cpp
    DEPENDS util
    HEADERS geometry.hpp)
