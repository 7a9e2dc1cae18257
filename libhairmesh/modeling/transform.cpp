// SPDX-License-Identifier: Apache-2.0
// Soft transforms, mirror modeling and keep-out (modeling.hpp). Each works on a copy of the
// mesh and swaps it in at the end, so an error anywhere (a missing mirror image, an unfinished
// relax, a vertex that stays inside) leaves the caller's mesh as it was.
#include "modeling/modeling_internal.hpp"
#include "util/error.hpp"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>

namespace hairmesh {

using internal::throwError;

namespace internal {

SolveResult relaxAfterEdit(HairMesh& m, const SolveOptions& solve, const std::vector<int32_t>& pins,
                           const char* what)
{
    SolveOptions o = solve;
    o.pins.insert(o.pins.end(), pins.begin(), pins.end());
    std::sort(o.pins.begin(), o.pins.end());
    o.pins.erase(std::unique(o.pins.begin(), o.pins.end()), o.pins.end());
    const auto cls = m.classifyVertices();
    std::size_t free = 0;
    for (std::size_t v = 0; v < cls.size(); ++v)
        free += cls[v] == VertexClass::Internal &&
                !std::binary_search(o.pins.begin(), o.pins.end(), int32_t(v));
    if (free == 0) return {};
    SolveResult r = relaxInternal(m, o);
    if (!r.state.success)
        throwError(ErrorCode::InvalidOperation, what, ": the internal vertices did not reach ",
                   "tolerance ", o.tolerance, " in ", r.state.iterations,
                   " iterations (relative residual ", r.state.relativeError, ")");
    return r;
}

} // namespace internal

namespace {

Vec3 reflect(const Vec3& p, const Vec3& point, const Vec3& n)
{
    return p - 2.0 * glm::dot(p - point, n) * n;
}

// The transform at weight w: angle, scale - 1 and translation multiplied by w.
Vec3 applyWeighted(const Transform& t, const Vec3& p, double w)
{
    Vec3 d = (Vec3(1.0) + w * (t.scale - Vec3(1.0))) * (p - t.pivot);
    if (t.angle != 0.0) d = glm::angleAxis(w * t.angle, glm::normalize(t.axis)) * d;
    return t.pivot + d + w * t.translation;
}

void checkTransform(const Transform& t)
{
    if (!internal::finite(t.translation) || !internal::finite(t.pivot) ||
        !internal::finite(t.axis) || !std::isfinite(t.angle) || !internal::finite(t.scale))
        throwError(ErrorCode::InvalidArgument, "transform: a value is not finite");
    if (t.angle != 0.0 && !(glm::length(t.axis) > 0))
        throwError(ErrorCode::InvalidArgument, "transform: a rotation needs a non-zero axis");
}

Vec3 gradientAt(const DistanceField& sdf, const Vec3& p)
{
    if (sdf.gradient) return sdf.gradient(p);
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
        Vec3 e(0.0);
        e[a] = sdf.step;
        g[a] = (sdf.distance(p + e) - sdf.distance(p - e)) / (2.0 * sdf.step);
    }
    return g;
}

// Moves p out along the gradient until its distance is >= margin - tolerance; false if it
// cannot.
bool pushOut(const KeepOutOptions& o, Vec3& p)
{
    double d = o.sdf.distance(p);
    for (int s = 0; s < o.maxSteps; ++s) {
        if (!std::isfinite(d)) return false;
        if (d >= o.margin - o.tolerance) return true;
        const Vec3 g = gradientAt(o.sdf, p);
        const double gl = glm::length(g);
        if (!(gl > 0) || !std::isfinite(gl)) return false;
        // Aim a little past the margin so the last step lands inside the tolerance band.
        p += (o.margin + 0.5 * o.tolerance - d) * (g / gl);
        d = o.sdf.distance(p);
    }
    return std::isfinite(d) && d >= o.margin - o.tolerance;
}

} // namespace

std::vector<int32_t> keepOut(HairMesh& mesh, const KeepOutOptions& o, const SolveOptions& solve)
{
    if (!o.sdf.distance)
        throwError(ErrorCode::InvalidArgument, "keep-out: no signed distance function given");
    if (!std::isfinite(o.margin) || !(o.tolerance > 0) || !(o.sdf.step > 0) || o.maxSteps < 1)
        throwError(ErrorCode::InvalidArgument,
                   "keep-out: margin must be finite, tolerance, step and maxSteps > 0");
    HairMesh work = mesh;
    const auto cls = work.classifyVertices();
    std::vector<int32_t> pushed, pins;
    for (int round = 0;; ++round) {
        std::vector<int32_t> inside;
        {
            Span<Vec3> pos = work.positions();
            for (std::size_t v = 0; v < pos.size(); ++v) {
                if (cls[v] == VertexClass::Root) continue;
                const double d = o.sdf.distance(pos[v]);
                if (std::isfinite(d) && d >= o.margin - o.tolerance) continue;
                if (round == 4 || !pushOut(o, pos[v]))
                    throwError(ErrorCode::InvalidOperation, "keep-out: vertex ", v, " at (",
                               pos[v].x, ", ", pos[v].y, ", ", pos[v].z,
                               ") stays inside the signed distance (", d, " < margin ", o.margin,
                               ")");
                inside.push_back(int32_t(v));
                if (cls[v] == VertexClass::Internal) pins.push_back(int32_t(v));
            }
        }
        if (inside.empty()) break;
        pushed.insert(pushed.end(), inside.begin(), inside.end());
        internal::relaxAfterEdit(work, solve, pins, "keep-out");
    }
    std::sort(pushed.begin(), pushed.end());
    pushed.erase(std::unique(pushed.begin(), pushed.end()), pushed.end());
    mesh = std::move(work);
    return pushed;
}

Vec3 selectionCentroid(const HairMesh& m, Span<const int32_t> vertices)
{
    internal::checkVertices(m, vertices, "centroid");
    if (vertices.empty()) throwError(ErrorCode::InvalidArgument, "centroid: no vertices");
    Vec3 c(0.0);
    for (int32_t v : vertices)
        c += m.positions()[std::size_t(v)];
    return c / double(vertices.size());
}

TransformResult transformVertices(HairMesh& mesh, Span<const int32_t> vertices, const Transform& t,
                                  const TransformOptions& o)
{
    const char* what = "transform";
    checkTransform(t);
    HairMesh work = mesh;
    std::vector<double> w = softWeights(work, vertices, o.soft);
    const auto cls = work.classifyVertices();
    std::vector<int32_t> pins; // selected internal vertices: held where the edit puts them
    for (int32_t v : vertices)
        if (cls[std::size_t(v)] == VertexClass::Internal) pins.push_back(v);

    const std::vector<Vec3> before(work.positions().begin(), work.positions().end());
    std::vector<Vec3> after = before;
    TransformResult result;
    if (!o.mirror) {
        for (std::size_t v = 0; v < w.size(); ++v)
            if (w[v] > 0) after[v] = applyWeighted(t, before[v], w[v]);
    } else {
        const Plane& pl = *o.mirror;
        const double tol = o.mirrorTolerance * std::max(internal::boundsDiagonal(before), 1e-300);
        const std::vector<int32_t> image = mirrorVertices(work, pl, tol);
        const Vec3 n = pl.normal / glm::length(pl.normal);
        // Symmetric weights: a vertex moves as much as its image does.
        std::vector<double> ws = w;
        for (std::size_t v = 0; v < w.size(); ++v) {
            if (w[v] > 0 && image[v] < 0)
                throwError(ErrorCode::InvalidOperation, "mirror: vertex ", v, " at (", before[v].x,
                           ", ", before[v].y, ", ", before[v].z, ") has no mirror image within ",
                           tol);
            if (image[v] >= 0) ws[v] = std::max(w[v], w[std::size_t(image[v])]);
        }
        for (int32_t v : vertices)
            if (image[std::size_t(v)] >= 0 && cls[std::size_t(v)] == VertexClass::Internal)
                pins.push_back(image[std::size_t(v)]);
        w.swap(ws);
        const double side =
            vertices.empty()
                ? 1.0
                : (glm::dot(selectionCentroid(work, vertices) - pl.point, n) < 0 ? -1.0 : 1.0);
        // The source side first, then each image as the reflection of its vertex.
        for (std::size_t v = 0; v < w.size(); ++v) {
            if (!(w[v] > 0)) continue;
            if (image[v] == int32_t(v)) {
                const Vec3 a = applyWeighted(t, before[v], w[v]);
                const Vec3 b =
                    reflect(applyWeighted(t, reflect(before[v], pl.point, n), w[v]), pl.point, n);
                const Vec3 mid = 0.5 * (a + b);
                after[v] = mid - glm::dot(mid - pl.point, n) * n;
            } else if (side * glm::dot(before[v] - pl.point, n) >= 0) {
                after[v] = applyWeighted(t, before[v], w[v]);
            }
        }
        for (std::size_t v = 0; v < w.size(); ++v) {
            if (!(w[v] > 0) || image[v] == int32_t(v)) continue;
            if (side * glm::dot(before[v] - pl.point, n) < 0)
                after[v] = reflect(after[std::size_t(image[v])], pl.point, n);
        }
    }
    for (std::size_t v = 0; v < w.size(); ++v) {
        if (!internal::finite(after[v]))
            throwError(ErrorCode::InvalidArgument, what, ": vertex ", v, " would not be finite");
        if (w[v] > 0) result.moved.push_back(int32_t(v));
    }
    {
        Span<Vec3> p = work.positions();
        std::copy(after.begin(), after.end(), p.begin());
    }
    if (o.relax) result.solve = internal::relaxAfterEdit(work, o.solve, pins, what);
    if (o.keepOut) {
        SolveOptions s = o.solve;
        s.pins.insert(s.pins.end(), pins.begin(), pins.end());
        result.pushed = keepOut(work, *o.keepOut, s);
    }
    mesh = std::move(work);
    return result;
}

TransformResult moveVertices(HairMesh& m, Span<const int32_t> v, const Vec3& offset,
                             const TransformOptions& o)
{
    Transform t;
    t.translation = offset;
    return transformVertices(m, v, t, o);
}

TransformResult rotateVertices(HairMesh& m, Span<const int32_t> v, const Vec3& pivot,
                               const Vec3& axis, double angle, const TransformOptions& o)
{
    Transform t;
    t.pivot = pivot;
    t.axis = axis;
    t.angle = angle;
    return transformVertices(m, v, t, o);
}

TransformResult scaleVertices(HairMesh& m, Span<const int32_t> v, const Vec3& pivot,
                              const Vec3& scale, const TransformOptions& o)
{
    Transform t;
    t.pivot = pivot;
    t.scale = scale;
    return transformVertices(m, v, t, o);
}

} // namespace hairmesh
