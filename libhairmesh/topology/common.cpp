// SPDX-License-Identifier: Apache-2.0
// Shared pieces of the topology operations (topo_internal.hpp) and the public conveniences
// remapIds / composeEdits.
#include "topology/topo_internal.hpp"

#include "util/union_find.hpp"

#include <algorithm>
#include <unordered_set>
#include <utility>

namespace hairmesh {
namespace internal {
namespace topo {

FaceRef faceRef(const MeshData& m, int32_t f, const char* op)
{
    const auto& off = m.faceOffset;
    if (f < 0 || f >= off.back())
        failArg(op, "face ", f, " does not exist (the mesh has ", off.back(), " faces)");
    auto it = std::upper_bound(off.begin(), off.end(), f);
    int32_t b = int32_t(it - off.begin()) - 1;
    return {b, f - off[b]};
}

void checkVertex(const MeshData& m, int32_t v, const char* op)
{
    if (v < 0 || std::size_t(v) >= m.positions.size())
        failArg(op, "vertex ", v, " does not exist (the mesh has ", m.positions.size(),
                " vertices)");
}

int32_t rootOf(const MeshData& m, int32_t v)
{
    while (m.parent[v] >= 0) v = m.parent[v];
    return v;
}

int32_t commonLayer(const MeshData& m, Span<const int32_t> faces, const char* op,
                    std::vector<int32_t>& bundles)
{
    if (faces.empty()) failArg(op, "no faces selected");
    bundles.clear();
    int32_t k = -1, first = -1;
    for (int32_t f : faces) {
        FaceRef r = faceRef(m, f, op);
        if (k < 0) { k = r.layer; first = f; }
        else if (r.layer != k)
            failOp(op, "faces ", first, " and ", f, " lie on different layers (", k, " and ",
                   r.layer, "); select faces of one layer");
        bundles.push_back(r.bundle);
    }
    return k;
}

std::vector<uint8_t> layerSelection(const MeshData& m, Span<const int32_t> faces, const char* op,
                                    const char* why, int32_t& layer)
{
    std::vector<int32_t> seeds;
    layer = commonLayer(m, faces, op, seeds);
    if (layer == 0) failOp(op, "face ", faces[0], " is on the root layer", why);
    return connectedBundles(m, layer, seeds);
}

std::vector<Use> usesOf(const MeshData& m, int32_t v, int32_t k)
{
    std::vector<Use> out;
    const std::size_t B = m.arity.size();
    for (std::size_t b = 0; b < B; ++b) {
        if (m.tip[b] < k) continue;
        int32_t c = cornerOf(m, int32_t(b), k, v);
        if (c >= 0) out.push_back({int32_t(b), c});
    }
    return out;
}

int32_t cornerOf(const MeshData& m, int32_t b, int32_t k, int32_t v)
{
    const int32_t* f = m.face(b, k);
    for (int32_t i = 0; i < m.arity[b]; ++i)
        if (f[i] == v) return i;
    return -1;
}

int32_t edgeCorner(const MeshData& m, int32_t b, int32_t k, int32_t a, int32_t v2)
{
    const int32_t n = m.arity[b];
    const int32_t* f = m.face(b, k);
    for (int32_t i = 0; i < n; ++i) {
        int32_t x = f[i], y = f[(i + 1) % n];
        if ((x == a && y == v2) || (x == v2 && y == a)) return i;
    }
    return -1;
}

std::vector<uint8_t> connectedBundles(const MeshData& m, int32_t k,
                                      const std::vector<int32_t>& seeds)
{
    const std::size_t B = m.arity.size();
    UnionFind sets(B);
    std::vector<int32_t> firstUser(m.positions.size(), -1);
    for (std::size_t b = 0; b < B; ++b) {
        if (m.tip[b] < k) continue;
        const int32_t* f = m.face(int32_t(b), k);
        for (int32_t i = 0; i < m.arity[b]; ++i) {
            int32_t& u = firstUser[f[i]];
            if (u < 0) { u = int32_t(b); continue; }
            sets.unite(u, int32_t(b));
        }
    }
    std::vector<uint8_t> seedRoot(B, 0), in(B, 0);
    for (int32_t s : seeds) seedRoot[sets.find(s)] = 1;
    for (std::size_t b = 0; b < B; ++b)
        if (m.tip[b] >= k && seedRoot[sets.find(int32_t(b))]) in[b] = 1;
    return in;
}

static void fillOrigin(const std::vector<int32_t>& map, std::size_t newCount,
                       std::vector<int32_t>& origin, std::vector<int32_t>& created)
{
    if (origin.size() != newCount) origin.assign(newCount, -2);
    std::vector<uint8_t> hit(newCount, 0);
    for (std::size_t o = 0; o < map.size(); ++o) {
        int32_t n = map[o];
        if (n < 0) continue;
        if (!hit[n]) { hit[n] = 1; origin[n] = int32_t(o); }  // ascending o: the smallest wins
    }
    created.clear();
    for (std::size_t n = 0; n < newCount; ++n) {
        if (!hit[n]) created.push_back(int32_t(n));
        if (origin[n] == -2) origin[n] = -1;
    }
}

void setVertices(MeshData& d, const MeshData& m, const Added& a)
{
    const std::size_t n = m.positions.size() + a.positions.size();
    auto cat = [n](auto& out, const auto& x, const auto& y) {
        out.clear();
        out.reserve(n);
        out.insert(out.end(), x.begin(), x.end());
        out.insert(out.end(), y.begin(), y.end());
    };
    cat(d.positions, m.positions, a.positions);
    cat(d.parent, m.parent, a.parent);
    cat(d.layer, m.layer, a.layer);
}

EditResult commit(HairMesh& mesh, std::unique_ptr<MeshData> d, EditResult r, bool recomputeLayers)
{
    if (recomputeLayers && !d->rebuildLayers())
        throw Error(ErrorCode::Unknown, "internal error: a topology edit produced a parent cycle");
#ifndef NDEBUG
    auto errors = validate(*d, 5);
    if (!errors.empty())
        throw Error(ErrorCode::Unknown,
                    "internal error: a topology edit broke the mesh: " + errors[0]);
#endif
    fillOrigins(r, d->positions.size(), std::size_t(d->faceOffset.back()));
    carryGroups(*d, internal::meshData(std::as_const(mesh)), &r.faceOrigin);
    d->topologyRevision = newTopologyRevision();
    r.topologyRevision = d->topologyRevision;
    internal::meshData(mesh) = std::move(*d);
    return r;
}

void fillOrigins(EditResult& r, std::size_t newVertexCount, std::size_t newFaceCount)
{
    fillOrigin(r.vertexMap, newVertexCount, r.vertexOrigin, r.newVertices);
    fillOrigin(r.faceMap, newFaceCount, r.faceOrigin, r.newFaces);
}

void prepareResult(EditResult& r, std::size_t newVertexCount, std::size_t newFaceCount)
{
    fillOrigins(r, newVertexCount, newFaceCount);
    r.topologyRevision = newTopologyRevision();
}

void finishInPlace(HairMesh& mesh, const EditResult& r)
{
    internal::meshData(mesh).topologyRevision = r.topologyRevision;
#ifndef NDEBUG
    auto errors = validate(internal::meshData(mesh), 5);
    if (!errors.empty())
        throw Error(ErrorCode::Unknown,
                    "internal error: a topology edit broke the mesh: " + errors[0]);
#endif
}

} // namespace topo
} // namespace internal

std::vector<int32_t> remapIds(Span<const int32_t> ids, const std::vector<int32_t>& map)
{
    std::vector<int32_t> out;
    std::unordered_set<int32_t> seen;
    for (int32_t i : ids) {
        if (i < 0 || std::size_t(i) >= map.size() || map[i] < 0) continue;
        if (seen.insert(map[i]).second) out.push_back(map[i]);
    }
    return out;
}

static std::vector<int32_t> composeMaps(const std::vector<int32_t>& a,
                                        const std::vector<int32_t>& b)
{
    std::vector<int32_t> out(a.size(), -1);
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] >= 0 && std::size_t(a[i]) < b.size()) out[i] = b[a[i]];
    return out;
}

static std::vector<int32_t> composeOrigins(const std::vector<int32_t>& first,
                                           const std::vector<int32_t>& second)
{
    std::vector<int32_t> out(second.size(), -1);
    for (std::size_t n = 0; n < second.size(); ++n) {
        int32_t mid = second[n];
        if (mid >= 0 && std::size_t(mid) < first.size()) out[n] = first[mid];
    }
    return out;
}

static std::vector<int32_t> notInImage(const std::vector<int32_t>& map, std::size_t count)
{
    std::vector<uint8_t> hit(count, 0);
    for (int32_t n : map)
        if (n >= 0 && std::size_t(n) < count) hit[n] = 1;
    std::vector<int32_t> out;
    for (std::size_t n = 0; n < count; ++n)
        if (!hit[n]) out.push_back(int32_t(n));
    return out;
}

EditResult composeEdits(const EditResult& first, const EditResult& second)
{
    EditResult r;
    r.vertexMap = composeMaps(first.vertexMap, second.vertexMap);
    r.faceMap = composeMaps(first.faceMap, second.faceMap);
    r.vertexOrigin = composeOrigins(first.vertexOrigin, second.vertexOrigin);
    r.faceOrigin = composeOrigins(first.faceOrigin, second.faceOrigin);
    r.newVertices = notInImage(r.vertexMap, second.vertexOrigin.size());
    r.newFaces = notInImage(r.faceMap, second.faceOrigin.size());
    r.topologyRevision = second.topologyRevision;
    return r;
}

} // namespace hairmesh
