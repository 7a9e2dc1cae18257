// SPDX-License-Identifier: Apache-2.0
// The modeler's geometric tools (docs/modeling.md): move, rotate and scale of a vertex
// selection with soft (proportional) falloff, mirror modeling, keep-out from a signed distance,
// and extrude along a path. After every edit the internal vertices are placed again by the
// section 3.3 solver (solve.hpp). Every call is transactional: on error the mesh is unchanged.
#pragma once

#include <hairmesh/select.hpp>
#include <hairmesh/solve.hpp>
#include <hairmesh/topology.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace hairmesh {

// Falloff curves of the soft selection, as a function of x = d / r in [0, 1] (d: the distance
// to the nearest selected vertex, r: the radius); the weight is 0 for d >= r and 1 on the
// selection itself.
//   Smooth    (1 - x^2)^2                 (C1 at both ends; the default)
//   Blender   3 t^2 - 2 t^3, t = 1 - x    (Blender's proportional-editing "Smooth")
//   Linear    1 - x
//   Sharp     (1 - x)^2                   (Blender's "Sharp")
//   Constant  1                           (everything within r moves rigidly)
enum class Falloff : int { Smooth = 0, Blender = 1, Linear = 2, Sharp = 3, Constant = 4 };

// The weight of the curve at distance d for radius r (r > 0, d >= 0).
HAIRMESH_API double falloffWeight(Falloff curve, double distance, double radius);

struct SoftSelection {
    double radius = 0.0; // 0: only the selection moves (hard selection)
    Falloff curve = Falloff::Smooth;
    // Root vertices lie on the scalp: the falloff leaves them where they are unless true
    // (a root vertex in the selection itself always moves).
    bool affectRoot = false;
    // Measure d along the mesh's edges (shortest paths over face edges and parent edges, as
    // Blender's "connected only") instead of straight: a separated lock is not reached across
    // the gap.
    bool connected = false;
};

// Per vertex, the weight of the soft selection: 1 on the selected vertices, the falloff of
// the Euclidean distance to the nearest selected vertex elsewhere.
HAIRMESH_API std::vector<double> softWeights(const HairMesh& mesh, Span<const int32_t> vertices,
                                             const SoftSelection& soft = {});

// A plane by a point and a normal (need not be unit length, must not be zero).
struct Plane {
    Vec3 point{0.0};
    Vec3 normal{1.0, 0.0, 0.0};
};

// For each vertex its mirror image across the plane: the vertex whose position is the
// reflection of its own within tolerance (itself for a vertex on the plane), -1 when none.
HAIRMESH_API std::vector<int32_t> mirrorVertices(const HairMesh& mesh, const Plane& plane,
                                                 double tolerance);

// A signed distance supplied by the caller (negative inside the body the hair must not enter;
// the volume module's signed distance plugs in here). gradient is optional: without it the
// gradient is taken by central differences of step `step` (mesh units).
struct DistanceField {
    std::function<double(const Vec3&)> distance;
    std::function<Vec3(const Vec3&)> gradient;
    double step = 1e-4;
};

struct KeepOutOptions {
    DistanceField sdf;
    double margin = 0.0;     // vertices end at a signed distance >= margin
    double tolerance = 1e-6; // accepted shortfall below margin (mesh units)
    int maxSteps = 20;       // projection steps along the gradient per vertex
};

// Pushes every non-root vertex with a signed distance below margin out along the gradient,
// then places the internal vertices again with the pushed internal ones held (repeated until
// none is inside, at most 4 rounds). Root vertices lie on the scalp and are left alone.
// Returns the vertices moved; throws Error(InvalidOperation) when a vertex stays inside.
HAIRMESH_API std::vector<int32_t> keepOut(HairMesh& mesh, const KeepOutOptions& options,
                                          const SolveOptions& solve = {});

// A rigid-plus-scale transform about a pivot: p -> pivot + R (s * (p - pivot)) + translation,
// R the rotation by angle (radians) about axis. With a soft weight w the angle, the scale's
// departure from 1 and the translation are multiplied by w (as Blender's proportional edit).
struct Transform {
    Vec3 translation{0.0};
    Vec3 pivot{0.0};
    Vec3 axis{0.0, 0.0, 1.0};
    double angle = 0.0;
    Vec3 scale{1.0};
};

struct TransformOptions {
    SoftSelection soft;
    // Mirror modeling: the edit is applied to the selection and, mirrored, to its mirror image
    // across the plane. The side holding the selection's centroid gets the transform, the other
    // side its reflection M T M, a vertex on the plane the mean of both (it stays on it). The
    // new positions of each mirrored pair are reflections of each other.
    std::optional<Plane> mirror;
    double mirrorTolerance = 1e-9; // relative to the mesh's bounding-box diagonal
    // Place the internal vertices again afterwards (paper 3.3). Selected internal vertices are
    // held where the edit put them (the paper's "any others the user wishes to fix").
    bool relax = true;
    SolveOptions solve;
    std::optional<KeepOutOptions> keepOut; // after the edit and the relax
};

struct TransformResult {
    std::vector<int32_t> moved;  // vertices the transform moved (weight > 0), ascending
    std::vector<int32_t> pushed; // vertices keep-out pushed out
    SolveResult solve;           // of the last relax (empty when there was none)
};

// Transforms the selected vertices (and, with soft falloff, their surroundings). Transactional.
// Throws Error(InvalidArgument) for a bad id or NaN, Error(InvalidOperation) when a weighted
// vertex has no mirror image or the relax does not reach its tolerance.
HAIRMESH_API TransformResult transformVertices(HairMesh& mesh, Span<const int32_t> vertices,
                                               const Transform& transform,
                                               const TransformOptions& options = {});
// Conveniences: a move by offset; a rotation about pivot; a scale about pivot.
HAIRMESH_API TransformResult moveVertices(HairMesh& mesh, Span<const int32_t> vertices,
                                          const Vec3& offset, const TransformOptions& options = {});
HAIRMESH_API TransformResult rotateVertices(HairMesh& mesh, Span<const int32_t> vertices,
                                            const Vec3& pivot, const Vec3& axis, double angle,
                                            const TransformOptions& options = {});
HAIRMESH_API TransformResult scaleVertices(HairMesh& mesh, Span<const int32_t> vertices,
                                           const Vec3& pivot, const Vec3& scale,
                                           const TransformOptions& options = {});
// The centroid of the vertices (a pivot).
HAIRMESH_API Vec3 selectionCentroid(const HairMesh& mesh, Span<const int32_t> vertices);

// A rotation-minimising frame along a polyline (double reflection, Wang et al. 2008):
// tangents, and normals transported from the first one (perpendicular to the first tangent;
// chosen when zero). Binormal = tangent x normal.
struct CurveFrames {
    std::vector<Vec3> points;
    std::vector<Vec3> tangents;
    std::vector<Vec3> normals;
    std::vector<double> arcLength; // from the first point
};
HAIRMESH_API CurveFrames rotationMinimisingFrames(Span<const Vec3> points,
                                                  const Vec3& firstNormal = Vec3(0.0));

struct PathExtrudeOptions {
    std::vector<Vec3> path; // >= 2 points: where the selection's centroid goes
    int layers = 0;         // new layers; 0: one per path segment
    // Sample a centripetal Catmull-Rom spline through the points (true) or the polyline.
    bool smooth = true;
    // Move the path so it starts at the selection's centroid (true) or take it as given.
    bool anchor = true;
    double twist = 0.0;    // radians about the tangent from start to end, linear in arc length
    double scaleEnd = 1.0; // the cross-section's scale at the end (> 0)
    double taper = 1.0;    // scale ramp s(t) = 1 + (scaleEnd - 1) t^taper, t arc length in
                           // [0, 1] (> 0; 1: linear)
    bool relax = true;     // place the internal vertices afterwards
    SolveOptions solve;
    std::optional<KeepOutOptions> keepOut;  // after the extrusion and its relax
};

// Extrudes the tip faces along a curve (buns, knots, braids): layer k's vertices are the tip
// vertices' offsets from their centroid c, carried by the rotation-minimising frame from the
// path's start to its sample k, twisted about the tangent and scaled:
//   V^k = C(t_k) + s(t_k) Rot(T(t_k), twist t_k) F(t_k) F(0)^T (V^0 - c),
// with t_k = k / layers of the arc length. Face Extrude makes the topology (paper 3.2).
HAIRMESH_API EditResult extrudeAlongPath(HairMesh& mesh, Span<const int32_t> tipFaces,
                                         const PathExtrudeOptions& options);

} // namespace hairmesh
