// SPDX-License-Identifier: Apache-2.0
// Face Divide and Edge Divide (paper 3.2), propagated through whole bundles.
#include "topology/topo_internal.hpp"

#include "util/edge_key.hpp"

#include <cmath>
#include <numeric>
#include <unordered_map>

namespace hairmesh {

using internal::MeshData;
using namespace internal::topo;

EditResult faceDivide(HairMesh& mesh, int32_t face, int32_t cornerA, int32_t cornerB)
{
    static const char* op = "face divide";
    const MeshData& m = internal::meshData(mesh);
    const FaceRef fr = faceRef(m, face, op);
    const int32_t b = fr.bundle, a = m.arity[b];
    for (int32_t c : {cornerA, cornerB})
        if (c < 0 || c >= a)
            failArg(op, "corner ", c, " of face ", face, " does not exist (the face has ", a,
                    " corners, 0 to ", a - 1, ")");
    const int32_t i = std::min(cornerA, cornerB), j = std::max(cornerA, cornerB);
    if (i == j) failOp(op, "corners ", cornerA, " and ", cornerB, " are the same corner");
    if (j - i == 1 || (i == 0 && j == a - 1))
        failOp(op, "corners ", cornerA, " and ", cornerB, " of face ", face,
               " are neighbours; a chord needs two corners that are not neighbours");
    // Part one: corners i..j; part two: j..a-1, 0..i (both keep the face's orientation).
    std::vector<int32_t> part[2];
    for (int32_t c = i; c <= j; ++c) part[0].push_back(c);
    for (int32_t c = j; c != i; c = (c + 1) % a) part[1].push_back(c);
    part[1].push_back(i);
    const int32_t* root = m.face(b, 0);
    for (const auto& p : part) {
        std::vector<Vec3> c;
        for (int32_t x : p) c.push_back(m.positions[root[x]]);
        if (!internal::rootFaceHasArea(c.data(), c.size()))
            failOp(op, "the chord from corner ", i, " to corner ", j, " of face ", face,
                   " would leave a root face of zero area");
    }

    const std::size_t B = m.arity.size();
    auto d = std::make_unique<MeshData>();
    d->positions = m.positions;
    d->parent = m.parent;
    d->layer = m.layer;
    d->arity = m.arity;
    d->tip = m.tip;
    d->arity[b] = int32_t(part[0].size());
    d->arity.push_back(int32_t(part[1].size()));
    d->tip.push_back(m.tip[b]);
    d->corners.reserve(m.corners.size() + std::size_t(m.tip[b] + 1) * 2);
    auto emit = [&](const std::vector<int32_t>& p) {
        for (int32_t l = 0; l <= m.tip[b]; ++l) {
            const int32_t* f = m.face(b, l);
            for (int32_t x : p) d->corners.push_back(f[x]);
        }
    };
    for (std::size_t c = 0; c < B; ++c) {
        if (int32_t(c) == b) emit(part[0]);
        else
            d->corners.insert(d->corners.end(), m.corners.begin() + m.cornerOffset[c],
                              m.corners.begin() + m.cornerOffset[c + 1]);
    }
    emit(part[1]);
    d->rebuildOffsets();

    EditResult r;
    r.vertexMap.resize(m.positions.size());
    std::iota(r.vertexMap.begin(), r.vertexMap.end(), 0);
    r.faceMap.resize(std::size_t(m.faceOffset.back()));
    std::iota(r.faceMap.begin(), r.faceMap.end(), 0);  // the new bundle comes last
    r.faceOrigin.assign(std::size_t(d->faceOffset.back()), -2);
    for (int32_t l = 0; l <= m.tip[b]; ++l)
        r.faceOrigin[d->faceOffset[B] + l] = m.faceOffset[b] + l;
    return commit(mesh, std::move(d), std::move(r), false);
}

EditResult edgeDivide(HairMesh& mesh, Edge edge, double t)
{
    static const char* op = "edge divide";
    const MeshData& m = internal::meshData(mesh);
    checkVertex(m, edge.a, op);
    checkVertex(m, edge.b, op);
    const std::string name = "edge " + edgeName(edge.a, edge.b);
    if (edge.a == edge.b) failArg(op, name, " has the same vertex at both ends");
    const int32_t k = m.layer[edge.a];
    if (m.layer[edge.b] != k)
        failOp(op, "vertices ", edge.a, " and ", edge.b, " lie on different layers (", k, " and ",
               m.layer[edge.b], "), so they form no edge");
    bool isEdge = false;
    for (std::size_t c = 0; c < m.arity.size() && !isEdge; ++c)
        isEdge = m.tip[c] >= k && edgeCorner(m, int32_t(c), k, edge.a, edge.b) >= 0;
    if (!isEdge) failOp(op, name, " is not an edge of any face on layer ", k);
    if (!std::isfinite(t) || !(t > 0.0 && t < 1.0))
        failArg(op, "t must be strictly between 0 and 1, not ", t);

    // Every bundle on the same root edge gains the vertex on every layer. t runs from the end
    // descending from root(a) to the one descending from root(b) on every layer.
    const int32_t r1 = rootOf(m, edge.a), r2 = rootOf(m, edge.b);
    struct Slot {
        int32_t bundle, corner;
        bool forward;
    };
    std::vector<Slot> slots;
    const std::size_t B = m.arity.size();
    std::vector<int32_t> slotOf(B, -1);
    for (std::size_t c = 0; c < B; ++c) {
        int32_t i = edgeCorner(m, int32_t(c), 0, r1, r2);
        if (i < 0) continue;
        slotOf[c] = int32_t(slots.size());
        slots.push_back({int32_t(c), i, m.face(int32_t(c), 0)[i] == r1});
    }
    auto d = std::make_unique<MeshData>();
    d->arity = m.arity;
    d->tip = m.tip;
    Added added;
    added.base = int32_t(m.positions.size());
    std::unordered_map<uint64_t, int32_t> onEdge;  // vertex pair -> new vertex
    int32_t maxTip = 0;
    for (const Slot& s : slots) maxTip = std::max(maxTip, m.tip[s.bundle]);
    for (int32_t l = 0; l <= maxTip; ++l) {
        for (const Slot& s : slots) {
            if (m.tip[s.bundle] < l) continue;
            const int32_t* f = m.face(s.bundle, l);
            int32_t x = f[s.corner], y = f[(s.corner + 1) % m.arity[s.bundle]];
            auto [it, fresh] = onEdge.emplace(internal::edgeKey(x, y), 0);
            if (!fresh) continue;
            const Vec3& from = m.positions[s.forward ? x : y];
            const Vec3& to = m.positions[s.forward ? y : x];
            it->second =
                added.add((1.0 - t) * from + t * to,
                          l == 0 ? -1 : onEdge.at(internal::edgeKey(m.parent[x], m.parent[y])), l);
        }
    }
    setVertices(*d, m, added);
    d->corners.reserve(m.corners.size() + onEdge.size() * 2);
    for (std::size_t c = 0; c < B; ++c) {
        if (slotOf[c] < 0) {
            d->corners.insert(d->corners.end(), m.corners.begin() + m.cornerOffset[c],
                              m.corners.begin() + m.cornerOffset[c + 1]);
            continue;
        }
        const int32_t a = m.arity[c], i = slots[slotOf[c]].corner;
        for (int32_t l = 0; l <= m.tip[c]; ++l) {
            const int32_t* f = m.face(int32_t(c), l);
            for (int32_t x = 0; x < a; ++x) {
                d->corners.push_back(f[x]);
                if (x == i)
                    d->corners.push_back(onEdge.at(internal::edgeKey(f[i], f[(i + 1) % a])));
            }
        }
        d->arity[c] = a + 1;
    }
    d->rebuildOffsets();
    EditResult r;
    r.vertexMap.resize(m.positions.size());
    std::iota(r.vertexMap.begin(), r.vertexMap.end(), 0);
    r.faceMap.resize(std::size_t(m.faceOffset.back()));
    std::iota(r.faceMap.begin(), r.faceMap.end(), 0);
    return commit(mesh, std::move(d), std::move(r), false);
}

} // namespace hairmesh
