// SPDX-License-Identifier: Apache-2.0
// Vertex and Edge Separate (paper 3.2): split a vertex shared by faces of one layer into
// coincident copies, propagated to every layer above so the vertex map stays one-to-many.
#include "topology/topo_internal.hpp"

#include "util/edge_key.hpp"
#include "util/union_find.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace hairmesh {

using internal::edgeKey;
using internal::MeshData;
using internal::UnionFind;
using namespace internal::topo;

namespace internal {
namespace topo {

EditResult separate(HairMesh& mesh, int32_t k, const std::vector<SeparateSeed>& seeds)
{
    MeshData& m = internal::meshData(mesh);
    const std::size_t V = m.positions.size();
    // Plan (nothing changes yet): the copies, the kept vertices that change parent, and the
    // corners that switch to a copy.
    Added added;
    added.base = int32_t(V);
    std::vector<std::pair<int32_t, int32_t>> reparent;  // kept vertex -> its group's parent
    std::vector<std::pair<int64_t, int32_t>> cornerEdits;  // corner index -> copy

    // One track per (bundle, corner) that uses a seed vertex on layer k, with its group; the
    // track follows the corner up the bundle. A vertex on layer m keeps its id for the lowest
    // group using it there; each other group gets a copy whose parent is that group's vertex
    // on layer m - 1.
    struct Track {
        int32_t bundle, corner, group;
    };
    std::vector<Track> tracks;
    for (const SeparateSeed& s : seeds)
        for (std::size_t i = 0; i < s.uses.size(); ++i)
            tracks.push_back({s.uses[i].bundle, s.uses[i].corner, s.group[i]});

    std::unordered_map<uint64_t, int32_t> below, here;  // (old vertex, group) -> copy
    std::unordered_map<int32_t, int32_t> keeper;
    auto groupVertex = [&](int32_t v, int32_t g) {
        auto it = below.find(pairKey(v, g));
        return it == below.end() ? v : it->second;
    };
    for (int32_t layer = k; !tracks.empty(); ++layer) {
        keeper.clear();
        here.clear();
        for (const Track& t : tracks) {
            int32_t v = m.face(t.bundle, layer)[t.corner];
            auto [it, fresh] = keeper.emplace(v, t.group);
            if (!fresh) it->second = std::min(it->second, t.group);
        }
        for (const Track& t : tracks) {
            int32_t v = m.face(t.bundle, layer)[t.corner];
            int32_t p = m.parent[v];
            int32_t newParent = layer == k || p < 0 ? p : groupVertex(p, t.group);
            if (keeper[v] == t.group) {
                if (newParent != p) reparent.push_back({v, newParent});
                continue;
            }
            auto [it, fresh] = here.emplace(pairKey(v, t.group), 0);
            if (fresh) it->second = added.add(m.positions[v], newParent, layer, v);
            cornerEdits.push_back(
                {m.cornerOffset[t.bundle] + int64_t(layer) * m.arity[t.bundle] + t.corner,
                 it->second});
        }
        below.swap(here);
        tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                    [&](const Track& t) { return m.tip[t.bundle] <= layer; }),
                     tracks.end());
    }
    EditResult r;
    r.vertexOrigin.assign(V, -2);
    r.vertexOrigin.insert(r.vertexOrigin.end(), added.origin.begin(), added.origin.end());
    r.vertexMap.resize(V);
    std::iota(r.vertexMap.begin(), r.vertexMap.end(), 0);
    r.faceMap.resize(std::size_t(m.faceOffset.back()));
    std::iota(r.faceMap.begin(), r.faceMap.end(), 0);
    prepareResult(r, V + added.positions.size(), r.faceMap.size());
    const std::size_t n = added.positions.size();
    reserveMore(m.positions, n);
    reserveMore(m.parent, n);
    reserveMore(m.layer, n);

    // Apply: nothing below throws.
    m.positions.insert(m.positions.end(), added.positions.begin(), added.positions.end());
    m.parent.insert(m.parent.end(), added.parent.begin(), added.parent.end());
    m.layer.insert(m.layer.end(), added.layer.begin(), added.layer.end());
    for (auto [v, p] : reparent) m.parent[v] = p;
    for (auto [c, v] : cornerEdits) m.corners[c] = v;
    finishInPlace(mesh, r);
    return r;
}

} // namespace topo
} // namespace internal

EditResult vertexSeparate(HairMesh& mesh, int32_t v, Span<const int32_t> faces)
{
    static const char* op = "vertex separate";
    const MeshData& m = internal::meshData(mesh);
    checkVertex(m, v, op);
    const int32_t k = m.layer[v];
    if (k == 0)
        failOp(op, "vertex ", v,
               " is on the root layer, which matches the scalp and is not separated; "
               "separate on layer 1 or above");
    SeparateSeed s{v, usesOf(m, v, k), {}};
    if (s.uses.size() < 2)
        failOp(op, "vertex ", v, " is used by only one face on layer ", k,
               "; there is nothing to separate");
    s.group.assign(s.uses.size(), 0);
    if (faces.empty()) {
        std::iota(s.group.begin(), s.group.end(), 0);
    } else {
        for (int32_t f : faces) {
            FaceRef fr = faceRef(m, f, op);
            auto it = std::find_if(s.uses.begin(), s.uses.end(),
                                   [&](const Use& u) { return u.bundle == fr.bundle; });
            if (fr.layer != k || it == s.uses.end())
                failOp(op, "face ", f, " is not one of the faces using vertex ", v, " on layer ",
                       k);
            int32_t& g = s.group[std::size_t(it - s.uses.begin())];
            if (g) failArg(op, "face ", f, " is selected twice");
            g = 1;
        }
        if (faces.size() == s.uses.size())
            failOp(op, "all ", faces.size(), " faces using vertex ", v,
                   " are selected; select the faces that get the copy, not all of them");
    }
    return separate(mesh, k, {s});
}

namespace {
// Faces of one layer using each vertex (CSR), built once for edge separate.
struct LayerUses {
    std::vector<int32_t> offset;
    std::vector<Use> uses;
    LayerUses(const MeshData& m, int32_t k)
    {
        const std::size_t B = m.arity.size();
        offset.assign(m.positions.size() + 1, 0);
        for (std::size_t b = 0; b < B; ++b)
            if (m.tip[b] >= k)
                for (int32_t i = 0; i < m.arity[b]; ++i) ++offset[m.face(int32_t(b), k)[i] + 1];
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        uses.resize(std::size_t(offset.back()));
        std::vector<int32_t> fill(offset.begin(), offset.end() - 1);
        for (std::size_t b = 0; b < B; ++b)  // ascending bundles: each vertex's list is sorted
            if (m.tip[b] >= k)
                for (int32_t i = 0; i < m.arity[b]; ++i)
                    uses[fill[m.face(int32_t(b), k)[i]]++] = {int32_t(b), i};
    }
    Span<const Use> of(int32_t v) const
    {
        return {uses.data() + offset[v], std::size_t(offset[v + 1] - offset[v])};
    }
};
} // namespace

EditResult edgeSeparate(HairMesh& mesh, Span<const Edge> edges)
{
    static const char* op = "edge separate";
    const MeshData& m = internal::meshData(mesh);
    if (edges.empty()) failArg(op, "no edges selected");
    int32_t k = -1;
    std::unordered_set<uint64_t> cut;
    for (const Edge& e : edges) {
        checkVertex(m, e.a, op);
        checkVertex(m, e.b, op);
        if (e.a == e.b)
            failArg(op, "edge ", edgeName(e.a, e.b), " has the same vertex at both ends");
        if (m.layer[e.a] != m.layer[e.b])
            failOp(op, "vertices ", e.a, " and ", e.b, " lie on different layers (", m.layer[e.a],
                   " and ", m.layer[e.b], "), so they form no edge");
        if (k < 0) k = m.layer[e.a];
        else if (m.layer[e.a] != k)
            failOp(op, "edge ", edgeName(e.a, e.b), " is on layer ", m.layer[e.a], " but edge ",
                   edgeName(edges[0].a, edges[0].b), " is on layer ", k,
                   "; cut one layer at a time");
        if (!cut.insert(edgeKey(e.a, e.b)).second)
            failArg(op, "edge ", edgeName(e.a, e.b), " is listed twice");
    }
    if (k == 0)
        failOp(op, "edge ", edgeName(edges[0].a, edges[0].b),
               " is on the root layer, which matches the scalp and is not separated; separate on "
               "layer 1 or above");

    const LayerUses lu(m, k);
    // The faces on each cut edge.
    std::vector<std::vector<int32_t>> edgeFaces(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) {
        for (const Use& u : lu.of(edges[e].a))
            if (edgeCorner(m, u.bundle, k, edges[e].a, edges[e].b) >= 0)
                edgeFaces[e].push_back(u.bundle);
        const std::string name = "edge " + edgeName(edges[e].a, edges[e].b);
        if (edgeFaces[e].empty()) failOp(op, name, " is not an edge of any face on layer ", k);
        if (edgeFaces[e].size() == 1)
            failOp(op, name, " is used by only one face on layer ", k,
                   "; it is a boundary edge already");
    }

    // Each end vertex: group the faces around it by what stays connected through uncut edges.
    std::vector<SeparateSeed> seeds;
    std::unordered_map<int32_t, std::size_t> seedOf;
    std::vector<int32_t> ends;
    for (const Edge& e : edges) { ends.push_back(e.a); ends.push_back(e.b); }
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    for (int32_t x : ends) {
        Span<const Use> uses = lu.of(x);
        const std::size_t n = uses.size();
        UnionFind sets(n);
        std::vector<uint8_t> touches(n, 0);
        std::unordered_map<int32_t, int32_t> viaNeighbour; // neighbour y -> a face with edge {x, y}
        for (std::size_t j = 0; j < n; ++j) {
            const int32_t a = m.arity[uses[j].bundle];
            const int32_t* f = m.face(uses[j].bundle, k);
            for (int32_t y : {f[(uses[j].corner + 1) % a], f[(uses[j].corner + a - 1) % a]}) {
                if (cut.count(edgeKey(x, y))) { touches[j] = 1; continue; }
                auto [it, fresh] = viaNeighbour.emplace(y, int32_t(j));
                if (!fresh) sets.unite(it->second, int32_t(j));
            }
        }
        // Components touching a cut edge, in order of their lowest bundle; the first of them and
        // every untouched component keep x.
        std::vector<int32_t> compGroup(n, -1), group(n, 0);
        std::vector<uint8_t> compTouches(n, 0);
        for (std::size_t j = 0; j < n; ++j)
            if (touches[j]) compTouches[sets.find(int32_t(j))] = 1;
        int32_t next = 0;
        for (std::size_t j = 0; j < n; ++j) {
            int32_t c = sets.find(int32_t(j));
            if (compTouches[c] && compGroup[c] < 0) compGroup[c] = next++;
            group[j] = compTouches[c] ? compGroup[c] : 0;
        }
        if (next <= 1) continue;
        seedOf[x] = seeds.size();
        seeds.push_back({x, std::vector<Use>(uses.begin(), uses.end()), group});
    }

    auto groupAt = [&](int32_t x, int32_t bundle) {
        auto it = seedOf.find(x);
        if (it == seedOf.end()) return 0;
        const SeparateSeed& s = seeds[it->second];
        for (std::size_t j = 0; j < s.uses.size(); ++j)
            if (s.uses[j].bundle == bundle) return s.group[j];
        return 0;
    };
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const auto& fs = edgeFaces[e];
        for (std::size_t i = 0; i < fs.size(); ++i)
            for (std::size_t j = i + 1; j < fs.size(); ++j)
                if (groupAt(edges[e].a, fs[i]) == groupAt(edges[e].a, fs[j]) &&
                    groupAt(edges[e].b, fs[i]) == groupAt(edges[e].b, fs[j]))
                    failOp(
                        op, "edge ", edgeName(edges[e].a, edges[e].b), " on layer ", k,
                        " cannot be separated: the faces around both of its ends stay connected; "
                        "cut a path of "
                        "edges that reaches the boundary or closes a loop, or separate a vertex");
    }
    return separate(mesh, k, seeds);
}

} // namespace hairmesh
