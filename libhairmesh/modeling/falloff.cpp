// SPDX-License-Identifier: Apache-2.0
// Soft-selection weights and mirror images: near-point queries on a grid of cell size r (or
// the mirror tolerance), so the cost is linear in the vertices near the selection.
#include "modeling/modeling_internal.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace hairmesh {

using internal::throwError;

namespace internal {

PointGrid::PointGrid(Span<const Vec3> points, double h) : mH(h)
{
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3& p = points[i];
        mCells[key(cell(p.x), cell(p.y), cell(p.z))].push_back(int32_t(i));
    }
}

double boundsDiagonal(Span<const Vec3> positions)
{
    if (positions.empty()) return 0.0;
    Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const Vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

void checkVertices(const HairMesh& m, Span<const int32_t> ids, const char* what)
{
    for (int32_t v : ids)
        if (v < 0 || std::size_t(v) >= m.vertexCount())
            throwError(ErrorCode::InvalidArgument, what, ": vertex ", v,
                       " does not exist (the mesh has ", m.vertexCount(), ")");
}

} // namespace internal

double falloffWeight(Falloff curve, double d, double r)
{
    if (!(r > 0) || !(d >= 0) || !std::isfinite(d))
        throwError(ErrorCode::InvalidArgument, "falloff: needs a radius > 0 and a distance >= 0");
    if (d >= r) return 0.0;
    const double x = d / r, t = 1.0 - x;
    switch (curve) {
    case Falloff::Smooth:
        return (1.0 - x * x) * (1.0 - x * x);
    case Falloff::Blender:
        return t * t * (3.0 - 2.0 * t);
    case Falloff::Linear:
        return t;
    case Falloff::Sharp:
        return t * t;
    case Falloff::Constant:
        return 1.0;
    }
    throwError(ErrorCode::InvalidArgument, "falloff: unknown curve ", int(curve));
}

std::vector<double> softWeights(const HairMesh& m, Span<const int32_t> vertices,
                                const SoftSelection& soft)
{
    internal::checkVertices(m, vertices, "soft selection");
    if (!std::isfinite(soft.radius) || soft.radius < 0)
        throwError(ErrorCode::InvalidArgument, "soft selection: the radius must be >= 0, not ",
                   soft.radius);
    falloffWeight(soft.curve, 0.0, 1.0); // checks the curve
    std::vector<double> w(m.vertexCount(), 0.0);
    for (int32_t v : vertices)
        w[std::size_t(v)] = 1.0;
    if (soft.radius == 0.0 || vertices.empty()) return w;

    const auto pos = m.positions();
    const auto layers = m.vertexLayers();
    if (soft.connected) {
        // Multi-source Dijkstra along the edges, cut at the radius.
        const internal::Adjacency adj = internal::vertexAdjacency(m);
        std::vector<double> dist(w.size(), std::numeric_limits<double>::infinity());
        using Item = std::pair<double, int32_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
        for (int32_t v : vertices) {
            dist[std::size_t(v)] = 0.0;
            queue.push({0.0, v});
        }
        while (!queue.empty()) {
            const auto [d, v] = queue.top();
            queue.pop();
            if (d > dist[std::size_t(v)]) continue;
            for (int64_t e = adj.offsets[std::size_t(v)]; e < adj.offsets[std::size_t(v) + 1];
                 ++e) {
                const int32_t u = adj.neighbours[std::size_t(e)];
                const double du = d + glm::distance(pos[std::size_t(v)], pos[std::size_t(u)]);
                if (du < dist[std::size_t(u)] && du < soft.radius) {
                    dist[std::size_t(u)] = du;
                    queue.push({du, u});
                }
            }
        }
        for (std::size_t v = 0; v < w.size(); ++v) {
            if (w[v] == 1.0 || (layers[v] == 0 && !soft.affectRoot)) continue;
            if (dist[v] < soft.radius) w[v] = falloffWeight(soft.curve, dist[v], soft.radius);
        }
        return w;
    }
    std::vector<Vec3> selected;
    for (int32_t v : vertices)
        selected.push_back(pos[std::size_t(v)]);
    const internal::PointGrid grid({selected.data(), selected.size()}, soft.radius);
    const double r2 = soft.radius * soft.radius;
    for (std::size_t v = 0; v < w.size(); ++v) {
        if (w[v] == 1.0 || (layers[v] == 0 && !soft.affectRoot)) continue;
        double best = std::numeric_limits<double>::infinity();
        grid.near(pos[v], [&](int32_t i) {
            const Vec3 d = pos[v] - selected[std::size_t(i)];
            best = std::min(best, glm::dot(d, d));
        });
        if (best < r2) w[v] = falloffWeight(soft.curve, std::sqrt(best), soft.radius);
    }
    return w;
}

std::vector<int32_t> mirrorVertices(const HairMesh& m, const Plane& plane, double tolerance)
{
    const double nn = glm::length(plane.normal);
    if (!internal::finite(plane.point) || !internal::finite(plane.normal) || !(nn > 0))
        throwError(ErrorCode::InvalidArgument, "mirror: the plane needs a finite point and a "
                                               "non-zero normal");
    if (!(tolerance > 0) || !std::isfinite(tolerance))
        throwError(ErrorCode::InvalidArgument, "mirror: the tolerance must be > 0");
    const Vec3 n = plane.normal / nn;
    const auto pos = m.positions();
    const internal::PointGrid grid(pos, tolerance);
    std::vector<int32_t> image(pos.size(), -1);
    const auto layers = m.vertexLayers();
    const double t2 = tolerance * tolerance;
    // The nearest reflection on the same layer (coincident separated copies: the lowest id).
    for (std::size_t v = 0; v < pos.size(); ++v) {
        const Vec3 r = pos[v] - 2.0 * glm::dot(pos[v] - plane.point, n) * n;
        double best = t2;
        grid.near(r, [&](int32_t i) {
            if (layers[std::size_t(i)] != layers[v]) return;
            const Vec3 d = pos[std::size_t(i)] - r;
            const double d2 = glm::dot(d, d);
            if (d2 < best || (d2 == best && image[v] >= 0 && i < image[v])) {
                best = d2;
                image[v] = i;
            }
        });
    }
    return image;
}

} // namespace hairmesh
