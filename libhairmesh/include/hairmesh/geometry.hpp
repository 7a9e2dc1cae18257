// SPDX-License-Identifier: Apache-2.0
// Pure geometric functions on caller buffers: polygons, mean value coordinates, Catmull-Rom.
#pragma once

#include <hairmesh/common.hpp>

#include <glm/vec2.hpp>
#include <vector>

namespace hairmesh {

using Vec2 = glm::dvec2;

// Best-fit plane of a 3D polygon: Newell's normal (unit; zero for a degenerate polygon), the
// centroid of the corners, and an orthonormal basis (u, v) with u x v = normal.
struct PolygonPlane {
    Vec3 origin{0.0};
    Vec3 normal{0.0};
    Vec3 u{0.0};
    Vec3 v{0.0};
    Vec2 project(const Vec3& p) const
    {
        Vec3 d = p - origin;
        return {d.x * u.x + d.y * u.y + d.z * u.z, d.x * v.x + d.y * v.y + d.z * v.z};
    }
};
HAIRMESH_API PolygonPlane polygonPlane(const Vec3* corners, std::size_t n);

// Area of a 3D polygon: half the length of Newell's vector (exact for planar polygons).
HAIRMESH_API double polygonArea(const Vec3* corners, std::size_t n);

// Triangulates a simple 2D polygon (convex or not, either orientation) by ear clipping;
// writes n - 2 index triples into triangles. Falls back to a fan when the polygon is not simple.
HAIRMESH_API void triangulatePolygon(std::vector<int32_t>& triangles, const Vec2* corners,
                                     std::size_t n);

// Mean value coordinates (Floater 2003; signed form of Hormann and Floater 2006 for concave
// polygons) of x in a 2D polygon. Writes n weights that sum to 1 with sum w_i v_i = x; exact
// Lagrange weights at a corner and linear weights on an edge.
HAIRMESH_API void meanValueCoordinates(double* weights, const Vec2* corners, std::size_t n,
                                       const Vec2& x);
// The same for a 3D polygon, after projecting x and the corners on the best-fit plane.
HAIRMESH_API void meanValueCoordinates3(double* weights, const Vec3* corners, std::size_t n,
                                        const Vec3& x);

// Catmull-Rom parameterisation: knot spacing |P_{i+1} - P_i|^alpha.
enum class SplineType : int { Centripetal = 0, Uniform = 1, Chordal = 2 };
HAIRMESH_API double splineAlpha(SplineType type);

// A C1 Catmull-Rom spline through points[0..n-1] (n >= 1) with the Barry-Goldman tangents for
// the knots of the given type; the ends use mirrored phantom points. Segment s (0 <= s < n-1)
// is evaluated at local u in [0, 1]; derivative is d/du of that segment.
struct HAIRMESH_API CatmullRom {
    std::vector<Vec3> points;
    std::vector<double> knots;     // n
    std::vector<Vec3> tangents;    // n, d/dt in knot units
    void build(const Vec3* pts, std::size_t n, SplineType type);
    Vec3 evaluate(std::size_t segment, double u, Vec3* derivative = nullptr) const;
};

} // namespace hairmesh
