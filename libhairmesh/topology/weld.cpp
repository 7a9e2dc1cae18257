// SPDX-License-Identifier: Apache-2.0
// Vertex and Edge Weld (paper 3.2): merge vertices of one layer that descend from the same root
// vertex, and their ancestors on every layer below, so each vertex keeps a single parent.
// Corners of one face descend from distinct root vertices, so no face gets a repeated corner.
#include "topology/topo_internal.hpp"

#include "util/union_find.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace hairmesh {

using internal::MeshData;
using namespace internal::topo;

namespace internal {
namespace topo {

EditResult weld(HairMesh& mesh, const std::vector<std::vector<int32_t>>& sets,
                const std::vector<int32_t>& anchors, WeldPosition position)
{
    MeshData& m = internal::meshData(mesh);
    const std::size_t V = m.positions.size();
    // Plan (nothing changes yet).
    UnionFind classes(V);  // the lowest id of a class survives
    std::vector<uint8_t> anchored(V, 0);
    for (int32_t a : anchors)
        for (int32_t v = a; v >= 0; v = m.parent[v]) anchored[v] = 1;
    std::vector<int32_t> touched;
    for (const auto& s : sets) {
        // Merge this layer, then the distinct parents one layer down, until they agree.
        std::vector<int32_t> cur = s;
        while (cur.size() > 1) {
            std::vector<int32_t> next;
            for (int32_t v : cur) {
                classes.unite(cur[0], v);
                touched.push_back(v);
                if (m.parent[v] >= 0) next.push_back(m.parent[v]);
            }
            std::sort(next.begin(), next.end());
            next.erase(std::unique(next.begin(), next.end()), next.end());
            cur.swap(next);
        }
    }
    EditResult r;
    r.vertexMap.assign(V, -1);
    int32_t count = 0;
    for (std::size_t v = 0; v < V; ++v)
        if (classes.find(int32_t(v)) == int32_t(v)) r.vertexMap[v] = count++;
    for (std::size_t v = 0; v < V; ++v) r.vertexMap[v] = r.vertexMap[classes.find(int32_t(v))];

    // Positions of merged sets: the mean (bitwise the common value when all coincide), or the
    // anchor's position. Only the touched vertices are visited, grouped by their new id.
    std::sort(touched.begin(), touched.end(), [&](int32_t x, int32_t y) {
        return r.vertexMap[x] != r.vertexMap[y] ? r.vertexMap[x] < r.vertexMap[y] : x < y;
    });
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    std::vector<std::pair<int32_t, Vec3>> merged;  // new id -> position
    for (std::size_t i = 0; i < touched.size();) {
        const int32_t n = r.vertexMap[touched[i]];
        const Vec3& keep = m.positions[touched[i]];  // the lowest id: the survivor
        std::size_t j = i;
        Vec3 sum(0.0);
        bool differ = false;
        int32_t anchor = -1;
        for (; j < touched.size() && r.vertexMap[touched[j]] == n; ++j) {
            const Vec3& p = m.positions[touched[j]];
            differ = differ || std::memcmp(&p, &keep, sizeof(Vec3)) != 0;
            sum += p;
            if (anchored[touched[j]]) anchor = touched[j];
        }
        if (position == WeldPosition::First && anchor >= 0)
            merged.push_back({n, m.positions[anchor]});
        else if (differ) merged.push_back({n, sum / double(j - i)});
        i = j;
    }
    r.faceMap.resize(std::size_t(m.faceOffset.back()));
    std::iota(r.faceMap.begin(), r.faceMap.end(), 0);
    prepareResult(r, std::size_t(count), r.faceMap.size());

    // Apply: compact in place (a survivor's new id is never above its old one), then the
    // merged positions and the corners. Nothing below throws.
    m.moveVertices(r.vertexMap, std::size_t(count));
    for (const auto& [n, p] : merged) m.positions[n] = p;
    for (int32_t& c : m.corners) c = r.vertexMap[c];
    finishInPlace(mesh, r);
    return r;
}

} // namespace topo
} // namespace internal

static void checkWeldSet(const MeshData& m, Span<const int32_t> vertices, const char* op)
{
    if (vertices.size() < 2) failArg(op, "select at least two vertices");
    const int32_t first = vertices[0];
    checkVertex(m, first, op);
    const int32_t root = rootOf(m, first);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const int32_t v = vertices[i];
        checkVertex(m, v, op);
        if (std::find(vertices.begin(), vertices.begin() + i, v) != vertices.begin() + i)
            failArg(op, "vertex ", v, " is listed twice");
        if (m.layer[v] != m.layer[first])
            failOp(op, "vertices ", first, " and ", v, " lie on different layers (", m.layer[first],
                   " and ", m.layer[v], "); only vertices of one layer can be welded");
        int32_t rv = rootOf(m, v);
        if (rv != root)
            failOp(op, "vertices ", first, " and ", v, " descend from different root vertices (",
                   root, " and ", rv, "); only vertices of the same root vertex can be welded");
    }
}

static void checkPosition(WeldPosition position, const char* op)
{
    if (position != WeldPosition::Mean && position != WeldPosition::First)
        failArg(op, "unknown position mode");
}

EditResult vertexWeld(HairMesh& mesh, Span<const int32_t> vertices, WeldPosition position)
{
    static const char* op = "vertex weld";
    checkPosition(position, op);
    checkWeldSet(internal::meshData(mesh), vertices, op);
    return weld(mesh, {std::vector<int32_t>(vertices.begin(), vertices.end())}, {vertices[0]},
                position);
}

EditResult vertexWeldSets(HairMesh& mesh, const std::vector<std::vector<int32_t>>& sets,
                          WeldPosition position)
{
    static const char* op = "vertex weld";
    checkPosition(position, op);
    if (sets.empty()) failArg(op, "no vertex sets given");
    std::vector<int32_t> anchors;
    for (const auto& s : sets) {
        checkWeldSet(internal::meshData(mesh), {s.data(), s.size()}, op);
        anchors.push_back(s[0]);
    }
    return weld(mesh, sets, anchors, position);
}

EditResult edgeWeld(HairMesh& mesh, Span<const Edge> edges, WeldPosition position)
{
    static const char* op = "edge weld";
    const MeshData& m = internal::meshData(mesh);
    if (edges.size() < 2) failArg(op, "select at least two edges");
    checkPosition(position, op);
    std::vector<int32_t> ends[2];
    int32_t rootA = -1, rootB = -1, k = -1;
    const Edge& e0 = edges[0];
    for (const Edge& e : edges) {
        checkVertex(m, e.a, op);
        checkVertex(m, e.b, op);
        const std::string name = "edge " + edgeName(e.a, e.b);
        if (e.a == e.b) failArg(op, name, " has the same vertex at both ends");
        if (m.layer[e.a] != m.layer[e.b])
            failOp(op, "vertices ", e.a, " and ", e.b,
                   " lie on different layers, so they form no edge");
        if (k < 0) k = m.layer[e.a];
        else if (m.layer[e.a] != k)
            failOp(op, name, " is on layer ", m.layer[e.a], " but edge ", edgeName(e0.a, e0.b),
                   " is on layer ", k, "; only edges of one layer can be welded");
        bool isEdge = false;
        for (std::size_t b = 0; b < m.arity.size() && !isEdge; ++b)
            isEdge = m.tip[b] >= k && edgeCorner(m, int32_t(b), k, e.a, e.b) >= 0;
        if (!isEdge) failOp(op, name, " is not an edge of any face on layer ", k);
        int32_t ra = rootOf(m, e.a), rb = rootOf(m, e.b);
        if (rootA < 0) { rootA = ra; rootB = rb; }
        int32_t x = e.a, y = e.b;
        if (ra == rootB && rb == rootA) std::swap(x, y);
        else if (!(ra == rootA && rb == rootB))
            failOp(op, "edges ", edgeName(e0.a, e0.b), " and ", edgeName(e.a, e.b),
                   " descend from different root edges (", edgeName(rootA, rootB), " and ",
                   edgeName(ra, rb), "); only edges of the same root edge can be welded");
        for (std::size_t i = 0; i < ends[0].size(); ++i)
            if (ends[0][i] == x && ends[1][i] == y) failArg(op, name, " is listed twice");
        ends[0].push_back(x);
        ends[1].push_back(y);
    }
    std::vector<std::vector<int32_t>> sets;
    std::vector<int32_t> anchors;
    for (auto& s : ends) {
        int32_t anchor = s[0];
        std::sort(s.begin(), s.end());
        s.erase(std::unique(s.begin(), s.end()), s.end());
        if (s.size() > 1) { sets.push_back(s); anchors.push_back(anchor); }
    }
    return weld(mesh, sets, anchors, position);
}

} // namespace hairmesh
