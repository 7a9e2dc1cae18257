/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): geometry (pure functions on caller buffers).
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_GEOMETRY_H
#define HAIRMESH_GEOMETRY_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Geometry (pure functions on caller buffers; geometry.hpp) ---------------------------- */

/* Area of a 3D polygon of n packed xyz corners (half the length of Newell's vector). */
HM_API HMError hmGetPolygonArea(const double* xyz, size_t n, double* area);
/* Mean value coordinates of point x (xyz) in a 3D polygon (n >= 3 packed xyz corners, projected
 * on its best-fit plane): n weights summing to 1 into weights. */
HM_API HMError hmGetMeanValueCoordinates(double* weights, const double* xyz, size_t n,
                                         const double* x);
/* Ear-clipping triangulation of a simple 2D polygon (n >= 3 packed xy corners, either
 * orientation): 3 * (n - 2) corner indices into triangles. */
HM_API HMError hmTriangulatePolygon(int32_t* triangles, const double* xy, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_GEOMETRY_H */
