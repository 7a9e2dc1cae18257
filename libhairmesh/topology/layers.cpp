// SPDX-License-Identifier: Apache-2.0
// Layer Insert and Layer Remove (paper 3.2). Both act on every face of the selected layer that
// is topologically connected to the selection: vertices of that layer and above used by those
// bundles are used by no other bundle (a sharing bundle would share on layer k too), so the
// bundles can gain or lose a layer without breaking the one-to-many vertex map.
#include "topology/topo_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace hairmesh {

using internal::MeshData;
using namespace internal::topo;

std::vector<int32_t> connectedLayerFaces(const HairMesh& mesh, Span<const int32_t> faces)
{
    const MeshData& m = internal::meshData(mesh);
    std::vector<int32_t> seeds;
    int32_t k = commonLayer(m, faces, "connected faces", seeds);
    std::vector<uint8_t> in = connectedBundles(m, k, seeds);
    std::vector<int32_t> out;
    for (std::size_t b = 0; b < in.size(); ++b)
        if (in[b]) out.push_back(m.faceOffset[b] + k);
    return out;
}

EditResult layerInsert(HairMesh& mesh, Span<const int32_t> faces, const LayerInsertOptions& options)
{
    static const char* op = "layer insert";
    MeshData& m = internal::meshData(mesh);  // changed only in the apply phase at the end
    int32_t k = 0;
    const std::vector<uint8_t> in = layerSelection(
        m, faces, op,
        "; a layer is inserted below the selected layer, and nothing can go below the root", k);
    // Strictly inside: t = 0 or 1 puts the new vertices on an existing layer (zero-length
    // edges), a subnormal t as good as on it.
    if (!(options.t > 0.0 && options.t < 1.0) || !std::isnormal(options.t))
        failArg(op,
                "t must be a normal number strictly between 0 (the layer below) and 1 (the "
                "selected layer), not ",
                options.t);
    const double t = options.t;
    const std::size_t B = m.arity.size();
    const std::size_t V = m.positions.size();

    // Plan: the new vertices, the layer-k vertices that hang from them, the vertices that move
    // up a layer (those of the connected bundles on layers >= k), the new offsets.
    Added added;
    added.base = int32_t(V);
    std::vector<int32_t> mid(V, -1);  // layer-k vertex -> its new parent on the new layer
    std::vector<int32_t> raised, lifted;
    std::vector<uint8_t> seen(V, 0);
    std::vector<int64_t> cornerOffset(B + 1, 0);
    std::vector<int32_t> faceOffset(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) {
        const int32_t a = m.arity[b], tip = m.tip[b] + (in[b] ? 1 : 0);
        cornerOffset[b + 1] = cornerOffset[b] + int64_t(a) * (tip + 1);
        faceOffset[b + 1] = faceOffset[b] + tip + 1;
        if (!in[b]) continue;
        const int32_t* f = m.face(int32_t(b), k);
        for (int32_t i = 0; i < a; ++i) {
            int32_t u = f[i];
            if (mid[u] >= 0) continue;
            int32_t p = m.parent[u];
            mid[u] = added.add((1.0 - t) * m.positions[p] + t * m.positions[u], p, k);
            raised.push_back(u);
        }
        for (const int32_t* c = f; c != m.corners.data() + m.cornerOffset[b + 1]; ++c)
            if (!seen[*c]) { seen[*c] = 1; lifted.push_back(*c); }
    }
    EditResult r;
    r.vertexMap.resize(V);
    std::iota(r.vertexMap.begin(), r.vertexMap.end(), 0);
    r.faceMap.reserve(std::size_t(m.faceOffset.back()));
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t l = 0; l <= m.tip[b]; ++l)
            r.faceMap.push_back(faceOffset[b] + (in[b] && l >= k ? l + 1 : l));
    prepareResult(r, V + added.positions.size(), std::size_t(faceOffset[B]));
    const std::size_t n = added.positions.size();
    const std::size_t oldCorners = m.corners.size();
    reserveMore(m.positions, n);
    reserveMore(m.parent, n);
    reserveMore(m.layer, n);
    reserveMore(m.corners, std::size_t(cornerOffset[B]) - oldCorners);

    // Apply: nothing below throws. Corner blocks move up, so go from the last bundle down.
    m.positions.insert(m.positions.end(), added.positions.begin(), added.positions.end());
    m.parent.insert(m.parent.end(), added.parent.begin(), added.parent.end());
    m.layer.insert(m.layer.end(), added.layer.begin(), added.layer.end());
    for (int32_t v : lifted) ++m.layer[v];
    for (int32_t u : raised) m.parent[u] = mid[u];
    m.corners.resize(std::size_t(cornerOffset[B]));
    int32_t* c = m.corners.data();
    for (std::size_t b = B; b-- > 0;) {
        const int64_t from = m.cornerOffset[b], to = cornerOffset[b], a = m.arity[b];
        const int64_t len = m.cornerOffset[b + 1] - from;
        if (!in[b]) {
            std::memmove(c + to, c + from, std::size_t(len) * sizeof(int32_t));
            continue;
        }
        const int64_t low = a * k;  // layers below k stay first
        std::memmove(c + to + low + a, c + from + low, std::size_t(len - low) * sizeof(int32_t));
        for (int64_t i = 0; i < a; ++i) c[to + low + i] = mid[c[to + low + a + i]];
        std::memmove(c + to, c + from, std::size_t(low) * sizeof(int32_t));
        m.tip[b] += 1;
    }
    std::copy(cornerOffset.begin(), cornerOffset.end(), m.cornerOffset.begin());
    std::copy(faceOffset.begin(), faceOffset.end(), m.faceOffset.begin());
    finishInPlace(mesh, r);
    return r;
}

EditResult layerRemove(HairMesh& mesh, Span<const int32_t> faces)
{
    static const char* op = "layer remove";
    MeshData& m = internal::meshData(mesh);  // changed only in the apply phase at the end
    int32_t k = 0;
    const std::vector<uint8_t> in = layerSelection(
        m, faces, op,
        ", which cannot be removed (it is the scalp); use face delete to remove root faces", k);
    const std::size_t B = m.arity.size();
    const std::size_t V = m.positions.size();

    // Plan: the layer-k vertices of these bundles go (no other bundle uses them), layer k+1
    // hangs from layer k-1, every vertex above moves down a layer.
    std::vector<uint8_t> state(V, 0);  // 1: removed, 2: moves down
    std::vector<int32_t> lowered;
    std::vector<std::pair<int32_t, int32_t>> reparent;
    std::vector<int64_t> cornerOffset(B + 1, 0);
    std::vector<int32_t> faceOffset(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) {
        const int32_t a = m.arity[b], tip = m.tip[b] - (in[b] ? 1 : 0);
        cornerOffset[b + 1] = cornerOffset[b] + int64_t(a) * (tip + 1);
        faceOffset[b + 1] = faceOffset[b] + tip + 1;
        if (!in[b]) continue;
        const int32_t* f = m.face(int32_t(b), k);
        for (int32_t i = 0; i < a; ++i) state[f[i]] = 1;
        if (m.tip[b] > k) {
            const int32_t* above = m.face(int32_t(b), k + 1);
            for (int32_t i = 0; i < a; ++i)
                reparent.push_back({above[i], m.parent[m.parent[above[i]]]});
        }
        for (const int32_t* c = f + a; c != m.corners.data() + m.cornerOffset[b + 1]; ++c)
            if (!state[*c]) { state[*c] = 2; lowered.push_back(*c); }
    }
    EditResult r;
    r.vertexMap.assign(V, -1);
    int32_t count = 0;
    for (std::size_t v = 0; v < V; ++v)
        if (state[v] != 1) r.vertexMap[v] = count++;
    r.faceMap.reserve(std::size_t(m.faceOffset.back()));
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t l = 0; l <= m.tip[b]; ++l) {
            int32_t nl = !in[b] || l < k ? l : l == k ? -1 : l - 1;
            r.faceMap.push_back(nl < 0 ? -1 : faceOffset[b] + nl);
        }
    prepareResult(r, std::size_t(count), std::size_t(faceOffset[B]));

    // Apply: nothing below throws; every array is compacted forward, in place.
    for (auto [v, p] : reparent) m.parent[v] = p;
    for (int32_t v : lowered) --m.layer[v];
    m.moveVertices(r.vertexMap, std::size_t(count));
    int32_t* c = m.corners.data();
    int64_t w = 0;
    for (std::size_t b = 0; b < B; ++b) {
        const int64_t a = m.arity[b];
        for (int32_t l = 0; l <= m.tip[b]; ++l) {
            if (in[b] && l == k) continue;
            const int64_t src = m.cornerOffset[b] + a * l;
            for (int64_t i = 0; i < a; ++i) c[w++] = r.vertexMap[c[src + i]];
        }
        m.tip[b] -= in[b] ? 1 : 0;
    }
    m.corners.resize(std::size_t(w));
    std::copy(cornerOffset.begin(), cornerOffset.end(), m.cornerOffset.begin());
    std::copy(faceOffset.begin(), faceOffset.end(), m.faceOffset.begin());
    finishInPlace(mesh, r);
    return r;
}

} // namespace hairmesh
