// SPDX-License-Identifier: Apache-2.0
// The selection of one level and its runs of layers (runs.hpp).
#include "subdiv/runs.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

uint64_t edgeKey(int32_t a, int32_t b)
{
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

} // namespace

Selection chooseFaces(const MeshData& m, const std::vector<uint8_t>& sel)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t V = int32_t(m.positions.size());
    const int32_t F = m.faceOffset[B];
    Selection s;
    for (int32_t b = 0; b < B; ++b)
        s.all = s.all && sel[b];
    s.edgeOffset.assign(B + 1, 0);
    for (int32_t b = 0; b < B; ++b)
        s.edgeOffset[b + 1] = s.edgeOffset[b] + m.arity[b];
    s.split.assign(s.edgeOffset[B], s.all ? 1 : 0);
    s.splitCount.assign(B, 0);
    s.included.assign(F, s.all ? 1 : 0);
    if (s.all) {
        for (int32_t b = 0; b < B; ++b)
            s.splitCount[b] = m.arity[b];
    } else {
        std::unordered_set<uint64_t> rootEdges;
        s.touched.assign(V, 0);
        for (int32_t b = 0; b < B; ++b) {
            if (!sel[b]) continue;
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i)
                rootEdges.insert(edgeKey(f0[i], f0[(i + 1) % a]));
            for (int64_t c = m.cornerOffset[b]; c < m.cornerOffset[b + 1]; ++c)
                s.touched[m.corners[c]] = 1;
        }
        for (int32_t b = 0; b < B; ++b) {
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i) {
                const bool split = sel[b] || rootEdges.count(edgeKey(f0[i], f0[(i + 1) % a])) != 0;
                s.split[s.edgeOffset[b] + i] = split;
                s.splitCount[b] += split;
            }
            for (int32_t k = 0; k <= m.tip[b]; ++k) {
                bool in = sel[b] || s.splitCount[b] > 0;
                const int32_t* f = m.face(b, k);
                for (int32_t i = 0; i < a && !in; ++i)
                    in = s.touched[f[i]] != 0;
                s.included[m.faceOffset[b] + k] = in;
            }
        }
    }
    for (int32_t b = 0; b < B; ++b)
        if (s.splitCount[b] > 0) s.active.push_back(b);
    return s;
}

void checkLoopTriangles(const MeshData& m, const std::vector<uint8_t>& sel, const Selection& s)
{
    for (int32_t b = 0; b < int32_t(m.arity.size()); ++b) {
        if (m.arity[b] == 3) continue;
        if (sel[b])
            throw Error(ErrorCode::InvalidOperation,
                        "subdivide: bundle " + std::to_string(b) + " has faces of " +
                            std::to_string(m.arity[b]) +
                            " corners; Loop subdivision needs triangles (use Catmull-Clark)");
        for (int32_t k = 0; k <= m.tip[b]; ++k)
            if (s.included[m.faceOffset[b] + k])
                throw Error(ErrorCode::InvalidOperation,
                            "subdivide: bundle " + std::to_string(b) + " (faces of " +
                                std::to_string(m.arity[b]) +
                                " corners) shares a vertex with the selection on layer " +
                                std::to_string(k) +
                                "; Loop subdivision needs triangles around the selected bundles");
    }
}

LayerIndex rootLayer(const MeshData& m)
{
    LayerIndex r;
    for (int32_t v = 0; v < int32_t(m.positions.size()); ++v)
        if (m.layer[v] == 0) r.vertices.push_back(v);
    r.start = {0, int32_t(r.vertices.size())};
    return r;
}

LayerIndex sortByLayer(const MeshData& m, int32_t layers)
{
    const int32_t V = int32_t(m.positions.size());
    LayerIndex r;
    r.start.assign(layers + 1, 0);
    for (int32_t v = 0; v < V; ++v)
        ++r.start[m.layer[v] + 1];
    for (int32_t k = 0; k < layers; ++k)
        r.start[k + 1] += r.start[k];
    r.vertices.resize(V);
    std::vector<int32_t> fill(r.start.begin(), r.start.end() - 1);
    for (int32_t v = 0; v < V; ++v)
        r.vertices[fill[m.layer[v]]++] = v;
    return r;
}

void findRuns(const MeshData& m, const Selection& s, const LayerIndex& layers, Runs& runs,
              std::vector<int32_t>& runOf)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t V = int32_t(m.positions.size());
    const int32_t L = int32_t(layers.start.size()) - 1;
    const std::vector<int32_t>& start = layers.start;
    std::vector<uint8_t> copiesBelow(L, 0);
    std::vector<int32_t> children(V, 0);
    for (int32_t v = 0; v < V; ++v)
        if (m.parent[v] >= 0) ++children[m.parent[v]];
    std::vector<uint8_t> onlyChildren(L, 1), endsHere(L, 0);
    for (int32_t v = 0; v < V; ++v)
        if (children[v] != 1) onlyChildren[m.layer[v]] = 0;
    for (int32_t b = 0; b < B; ++b)
        endsHere[m.tip[b]] = 1;
    for (int32_t k = 1; k < L; ++k)
        copiesBelow[k] = onlyChildren[k - 1] && !endsHere[k - 1] &&
                         start[k + 1] - start[k] == start[k] - start[k - 1];
    if (!s.all)
        for (int32_t b = 0; b < B; ++b)
            for (int32_t k = 1; k <= m.tip[b]; ++k)
                if (s.included[m.faceOffset[b] + k] != s.included[m.faceOffset[b] + k - 1])
                    copiesBelow[k] = 0;
    runOf.resize(L);
    for (int32_t k = 0; k < L; ++k) {
        if (k > 0 && !copiesBelow[k]) {
            runs.emplace_back();
            runs.back().k0 = k;
        }
        runs.back().k1 = k;
        runOf[k] = int32_t(runs.size()) - 1;
    }
}

void prepareRun(Run& run, const MeshData& m, const Selection& s, const int32_t* first,
                const int32_t* last, std::vector<int32_t>& local, std::vector<int32_t>& descFace)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t k0 = run.k0;
    int32_t faceCount = 0, cornerCount = 0;
    for (int32_t b = 0; b < B; ++b) {
        if (m.tip[b] < k0 || !s.included[m.faceOffset[b] + k0]) continue;
        const int32_t* f = m.face(b, k0);
        for (int32_t i = 0; i < m.arity[b]; ++i)
            local[f[i]] = 0;
        ++faceCount;
        cornerCount += m.arity[b];
    }
    run.localVertex.reserve(std::size_t(last - first));
    for (const int32_t* j = first; j != last; ++j) {
        const int32_t v = *j;
        if (local[v] < 0) continue;
        local[v] = int32_t(run.localVertex.size());
        run.localVertex.push_back(v);
    }
    run.vertsPerFace.resize(faceCount);
    run.faceVerts.resize(cornerCount);
    run.faceStart.resize(std::size_t(faceCount) + 1);
    int32_t* faceVerts = run.faceVerts.data();
    for (int32_t b = 0, df = 0, c = 0; b < B; ++b) {
        if (m.tip[b] < k0 || !s.included[m.faceOffset[b] + k0]) continue;
        descFace[m.faceOffset[b] + k0] = df;
        run.vertsPerFace[df] = m.arity[b];
        run.faceStart[df] = c;
        const int32_t* f = m.face(b, k0);
        for (int32_t i = 0; i < m.arity[b]; ++i)
            faceVerts[c++] = local[f[i]];
        run.faceStart[++df] = c;
    }
}

void followUpperLayers(const MeshData& m, const LayerIndex& layers, Runs& runs,
                       std::vector<int32_t>& local)
{
    auto checkFinite = [&](int32_t v) {
        const Vec3& p = m.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: vertex " + std::to_string(v) + " has a non-finite position");
    };
    const std::vector<int32_t>& byLayer = layers.vertices;
    for (Run& run : runs) {
        const int32_t k0 = run.k0;
        for (int32_t j = layers.start[k0]; j < layers.start[k0 + 1]; ++j)
            if (local[byLayer[j]] >= 0) checkFinite(byLayer[j]);
        run.step.assign(run.k1 - k0 + 1, 0);
        run.stepUniform.assign(run.k1 - k0 + 1, 1);
        for (int32_t k = k0 + 1; k <= run.k1; ++k) {
            bool known = false;
            std::ptrdiff_t& step = run.step[k - k0];
            for (int32_t j = layers.start[k]; j < layers.start[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                const int32_t l = local[m.parent[v]];
                local[v] = l;
                if (l < 0) continue;
                checkFinite(v);
                const std::ptrdiff_t d = std::ptrdiff_t(v) - m.parent[v];
                if (!known) step = d;
                known = true;
                if (d != step) run.stepUniform[k - k0] = 0;
            }
        }
    }
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
