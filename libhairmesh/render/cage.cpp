// SPDX-License-Identifier: Apache-2.0
// The hair mesh drawn as the paper's figures draw it: every layer face and the side walls
// between layers as (translucent) triangles, root and tip faces told apart, the edges as thin
// tubes (Embree round linear curves) and the vertices as spheres classed root, external or
// internal.
#include "render/scene_impl.hpp"

#include "util/edge_key.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_set>

namespace hairmesh {

using namespace internal;

namespace {

struct CageGeometry {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> triangles;
    std::vector<int64_t> triangleFace;
    std::vector<int8_t> triangleClass;
    std::vector<std::pair<int32_t, int32_t>> edges;
};

void addPolygon(CageGeometry& c, const std::vector<int32_t>& poly, int64_t face, int8_t cls)
{
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        c.triangles.insert(c.triangles.end(), {uint32_t(poly[0]), uint32_t(poly[k]),
                                               uint32_t(poly[k + 1])});
        c.triangleFace.push_back(face);
        c.triangleClass.push_back(cls);
    }
}

// Layer faces, side walls (each once, whichever bundles share it) and edges.
CageGeometry buildCage(const HairMesh& mesh)
{
    CageGeometry c;
    for (const Vec3& p : mesh.positions()) c.positions.emplace_back(p);
    auto parents = mesh.vertexParents();
    std::set<std::array<int32_t, 4>> walls;
    std::unordered_set<uint64_t> edges;
    auto addEdge = [&](int32_t a, int32_t b) {
        if (a != b && edges.insert(edgeKey(a, b)).second) c.edges.emplace_back(a, b);
    };
    for (int32_t b = 0; b < int32_t(mesh.bundleCount()); ++b) {
        const int32_t tip = mesh.bundleTip(b);
        for (int32_t k = 0; k <= tip; ++k) {
            Span<const int32_t> f = mesh.bundleFace(b, k);
            std::vector<int32_t> poly(f.begin(), f.end());
            int8_t cls = k == 0 ? 0 : (k == tip ? 2 : 1);
            addPolygon(c, poly, mesh.faceId(b, k), cls);
            for (std::size_t i = 0; i < poly.size(); ++i) {
                int32_t v0 = poly[i], v1 = poly[(i + 1) % poly.size()];
                addEdge(v0, v1);
                if (k == 0) continue;
                int32_t p0 = parents[std::size_t(v0)], p1 = parents[std::size_t(v1)];
                addEdge(v0, p0);
                std::array<int32_t, 4> key{v0, v1, p0, p1};
                std::sort(key.begin(), key.end());
                if (walls.insert(key).second) addPolygon(c, {p0, p1, v1, v0}, -1, 1);
            }
        }
    }
    return c;
}

} // namespace

void RayScene::setCage(const HairMesh& mesh, float edgeRadius)
{
    if (!(edgeRadius >= 0.0f) || !std::isfinite(edgeRadius))
        throwError(ErrorCode::InvalidArgument, "setCage: edgeRadius must be >= 0");
    if (mesh.bundleCount() == 0) throwError(ErrorCode::InvalidArgument, "setCage: empty mesh");
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : mesh.positions()) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throwError(ErrorCode::InvalidArgument, "setCage: a vertex is NaN or infinite");
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (edgeRadius == 0.0f) edgeRadius = std::max(1e-6f, 0.0012f * float(glm::length(hi - lo)));
    Impl& m = *mImpl;
    if (m.cageFaceGeom != RTC_INVALID_GEOMETRY_ID)
        throwError(ErrorCode::InvalidOperation, "setCage: the scene has a cage already");
    CageGeometry c = buildCage(mesh);
    RTCDevice dev = embreeDevice();

    RTCGeometry faces = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* fv = static_cast<float*>(rtcSetNewGeometryBuffer(
        faces, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, c.positions.size()));
    auto* fi = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        faces, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, c.triangles.size() / 3));
    std::copy(&c.positions[0].x, &c.positions[0].x + 3 * c.positions.size(), fv);
    std::copy(c.triangles.begin(), c.triangles.end(), fi);
    m.cageFaceGeom = m.attach(faces, HitKind::CageFace, 0);
    m.cageTriangleFace = std::move(c.triangleFace);
    m.cageTriangleClass = std::move(c.triangleClass);

    RTCGeometry tubes = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* ev = static_cast<float*>(rtcSetNewGeometryBuffer(
        tubes, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 16, 2 * c.edges.size()));
    auto* ei = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        tubes, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, 4, c.edges.size()));
    for (std::size_t e = 0; e < c.edges.size(); ++e) {
        for (int end = 0; end < 2; ++end) {
            const glm::vec3& p =
                c.positions[std::size_t(end ? c.edges[e].second : c.edges[e].first)];
            float* o = ev + 4 * (2 * e + std::size_t(end));
            o[0] = p.x; o[1] = p.y; o[2] = p.z; o[3] = edgeRadius;
        }
        ei[e] = uint32_t(2 * e);
    }
    m.attach(tubes, HitKind::CageEdge, 0);

    auto classes = mesh.classifyVertices();
    RTCGeometry spheres = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* sv = static_cast<float*>(rtcSetNewGeometryBuffer(
        spheres, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 16, c.positions.size()));
    m.cageVertexClass.resize(c.positions.size());
    for (std::size_t v = 0; v < c.positions.size(); ++v) {
        sv[4 * v] = c.positions[v].x;
        sv[4 * v + 1] = c.positions[v].y;
        sv[4 * v + 2] = c.positions[v].z;
        sv[4 * v + 3] = 2.0f * edgeRadius;
        m.cageVertexClass[v] = int8_t(classes[v]);
        m.grow(c.positions[v], 2.0f * edgeRadius);
    }
    m.attach(spheres, HitKind::CageVertex, 0);
    checkEmbree("building the cage");
}

} // namespace hairmesh
