// SPDX-License-Identifier: Apache-2.0
// A run's base level with every relation, for OpenSubdiv's factory (base_topology.hpp).
#include "subdiv/base_topology.hpp"

#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

// The edges as first met, each vertex's faces ascending and its edges in creation order; false
// on anything OpenSubdiv would call non-manifold while doing the same.
bool findEdges(BaseTopology& t)
{
    const int32_t V = t.vertexCount, F = t.faceCount;
    const int32_t* faceStart = t.faceStart;
    const int32_t* faceVerts = t.faceVerts;
    const int32_t C = faceStart[F];
    // A manifold vertex of n corners has n faces and n or n + 1 edges.
    t.vertexStart.assign(std::size_t(V) + 1, 0);
    for (int32_t c = 0; c < C; ++c)
        ++t.vertexStart[faceVerts[c] + 1];
    for (int32_t v = 0; v < V; ++v)
        t.vertexStart[v + 1] += t.vertexStart[v];
    t.vertexFaces.resize(C);
    t.vertexInFace.resize(C);
    t.vertexEdges.resize(std::size_t(C) + V);
    t.vertexEdgeCount.assign(V, 0);
    std::vector<int32_t> farEnd(std::size_t(C) + V); // per vertex edge: its other end
    std::vector<int32_t> faceFill(t.vertexStart.begin(), t.vertexStart.end() - 1);
    t.faceEdges.resize(C);
    t.edgeVerts.resize(2 * std::size_t(C));
    t.edgeFaces.resize(2 * std::size_t(C));
    t.edgeInFace.resize(2 * std::size_t(C));
    int32_t E = 0;
    for (int32_t f = 0; f < F; ++f) {
        const int32_t c0 = faceStart[f], n = faceStart[f + 1] - c0;
        if (n > OpenSubdiv::Vtr::VALENCE_LIMIT) return false;
        for (int32_t i = 0; i < n; ++i) {
            const int32_t v0 = faceVerts[c0 + i], v1 = faceVerts[c0 + (i + 1 == n ? 0 : i + 1)];
            if (v0 == v1) return false; // a degenerate edge
            int32_t& fill = faceFill[v0];
            if (fill > t.vertexStart[v0] && t.vertexFaces[fill - 1] == f) return false;
            t.vertexFaces[fill] = f;
            t.vertexInFace[fill++] = uint16_t(i);
            const int32_t s0 = t.vertexStart[v0] + v0, count = t.vertexEdgeCount[v0];
            int32_t k = 0;
            while (k < count && farEnd[s0 + k] != v1)
                ++k;
            int32_t e;
            if (k < count) {
                // The edge's second face, which must run it the other way.
                e = t.vertexEdges[s0 + k];
                if (t.edgeFaces[2 * e + 1] >= 0 || t.edgeFaces[2 * e] == f ||
                    t.edgeVerts[2 * e] != v1)
                    return false;
                t.edgeFaces[2 * e + 1] = f;
                t.edgeInFace[2 * e + 1] = uint16_t(i);
            } else {
                e = E++;
                for (const int32_t v : {v0, v1}) {
                    const int32_t s = t.vertexStart[v] + v, m = t.vertexEdgeCount[v]++;
                    if (m == t.vertexStart[v + 1] - t.vertexStart[v] + 1) return false;
                    t.vertexEdges[s + m] = e;
                    farEnd[s + m] = v == v0 ? v1 : v0;
                }
                t.edgeVerts[2 * e] = v0;
                t.edgeVerts[2 * e + 1] = v1;
                t.edgeFaces[2 * e] = f;
                t.edgeFaces[2 * e + 1] = -1;
                t.edgeInFace[2 * e] = uint16_t(i);
                t.edgeInFace[2 * e + 1] = 0;
            }
            t.faceEdges[c0 + i] = e;
        }
    }
    t.edgeCount = E;
    return true;
}

// Puts vertex v's faces and edges in rotational order, in place; false where they do not form
// one fan (OpenSubdiv marks such a vertex non-manifold).
bool orderAround(BaseTopology& t, int32_t v)
{
    const int32_t f0 = t.vertexStart[v], faces = t.vertexStart[v + 1] - f0;
    const int32_t e0 = f0 + v, edges = t.vertexEdgeCount[v];
    if (faces == 0 || edges < 2 || edges < faces || edges - faces > 1 ||
        edges > OpenSubdiv::Vtr::VALENCE_LIMIT)
        return false;
    int32_t face = t.vertexFaces[f0], corner = t.vertexInFace[f0];
    int32_t edge = t.faceEdges[t.faceStart[face] + corner];
    if (edges > faces) {
        for (int32_t s = e0; s < e0 + edges; ++s) {
            const int32_t e = t.vertexEdges[s];
            if (t.edgeFaces[2 * e + 1] >= 0) continue;
            edge = e;
            face = t.edgeFaces[2 * e];
            corner = t.edgeInFace[2 * e];
            if (t.edgeVerts[2 * e] == v) break; // else v is the corner after the edge's start
            corner = corner + 1 == t.faceStart[face + 1] - t.faceStart[face] ? 0 : corner + 1;
        }
    }
    int32_t* vf = t.vertexFaces.data() + f0;
    uint16_t* vfi = t.vertexInFace.data() + f0;
    int32_t* ve = t.vertexEdges.data() + e0;
    vf[0] = face;
    vfi[0] = uint16_t(corner);
    ve[0] = edge;
    const int32_t first = edge;
    for (int32_t ne = 1, nf = 1; ne < edges;) {
        const int32_t c0 = t.faceStart[face], n = t.faceStart[face + 1] - c0;
        const int32_t next = t.faceEdges[c0 + (corner == 0 ? n - 1 : corner - 1)];
        if (next == edge || next == first) return false;
        ve[ne++] = next;
        if (nf < faces) {
            const int32_t* ef = t.edgeFaces.data() + 2 * next;
            if (ef[1] < 0 && ef[0] == face) return false;
            const int32_t k = ef[0] == face ? 1 : 0;
            face = ef[k];
            corner = t.edgeInFace[2 * next + k];
            vf[nf] = face;
            vfi[nf++] = uint16_t(corner);
        }
        edge = next;
    }
    return true;
}

} // namespace

bool buildBaseTopology(BaseTopology& t, int32_t vertexCount, int32_t faceCount,
                       const int32_t* faceStart, const int32_t* faceVerts)
{
    t.vertexCount = vertexCount;
    t.faceCount = faceCount;
    t.faceStart = faceStart;
    t.faceVerts = faceVerts;
    if (vertexCount == 0 || faceCount == 0 || !findEdges(t)) return false;
    for (int32_t v = 0; v < vertexCount; ++v)
        if (!orderAround(t, v)) return false;
    return true;
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh

namespace OpenSubdiv {
namespace OPENSUBDIV_VERSION {
namespace Far {

using hairmesh::internal::subdiv::BaseTopology;

template <>
bool TopologyRefinerFactory<BaseTopology>::resizeComponentTopology(TopologyRefiner& refiner,
                                                                   const BaseTopology& t)
{
    setNumBaseVertices(refiner, t.vertexCount);
    setNumBaseFaces(refiner, t.faceCount);
    setNumBaseEdges(refiner, t.edgeCount);
    for (int f = 0; f < t.faceCount; ++f)
        setNumBaseFaceVertices(refiner, f, t.faceStart[f + 1] - t.faceStart[f]);
    for (int e = 0; e < t.edgeCount; ++e)
        setNumBaseEdgeFaces(refiner, e, t.edgeFaces[2 * e + 1] < 0 ? 1 : 2);
    for (int v = 0; v < t.vertexCount; ++v) {
        setNumBaseVertexFaces(refiner, v, t.vertexStart[v + 1] - t.vertexStart[v]);
        setNumBaseVertexEdges(refiner, v, t.vertexEdgeCount[v]);
    }
    return true;
}

template <>
bool TopologyRefinerFactory<BaseTopology>::assignComponentTopology(TopologyRefiner& refiner,
                                                                   const BaseTopology& t)
{
    for (int f = 0; f < t.faceCount; ++f) {
        IndexArray verts = getBaseFaceVertices(refiner, f);
        IndexArray edges = getBaseFaceEdges(refiner, f);
        const int c0 = t.faceStart[f];
        for (int i = 0; i < verts.size(); ++i) {
            verts[i] = t.faceVerts[c0 + i];
            edges[i] = t.faceEdges[c0 + i];
        }
    }
    for (int e = 0; e < t.edgeCount; ++e) {
        IndexArray verts = getBaseEdgeVertices(refiner, e);
        verts[0] = t.edgeVerts[2 * e];
        verts[1] = t.edgeVerts[2 * e + 1];
        IndexArray faces = getBaseEdgeFaces(refiner, e);
        LocalIndexArray inFaces = getBaseEdgeFaceLocalIndices(refiner, e);
        for (int k = 0; k < faces.size(); ++k) {
            faces[k] = t.edgeFaces[2 * e + k];
            inFaces[k] = t.edgeInFace[2 * e + k];
        }
    }
    for (int v = 0; v < t.vertexCount; ++v) {
        const int f0 = t.vertexStart[v], e0 = f0 + v;
        IndexArray faces = getBaseVertexFaces(refiner, v);
        LocalIndexArray inFaces = getBaseVertexFaceLocalIndices(refiner, v);
        for (int i = 0; i < faces.size(); ++i) {
            faces[i] = t.vertexFaces[f0 + i];
            inFaces[i] = t.vertexInFace[f0 + i];
        }
        IndexArray edges = getBaseVertexEdges(refiner, v);
        LocalIndexArray inEdges = getBaseVertexEdgeLocalIndices(refiner, v);
        for (int i = 0; i < edges.size(); ++i) {
            edges[i] = t.vertexEdges[e0 + i];
            inEdges[i] = LocalIndex(t.edgeVerts[2 * edges[i] + 1] == v);
        }
    }
    return true;
}

} // namespace Far
} // namespace OPENSUBDIV_VERSION
} // namespace OpenSubdiv

namespace hairmesh {
namespace internal {
namespace subdiv {

OpenSubdiv::Far::TopologyRefiner* createRefiner(const BaseTopology& t,
                                                OpenSubdiv::Sdc::SchemeType scheme,
                                                OpenSubdiv::Sdc::Options options)
{
    using Factory = OpenSubdiv::Far::TopologyRefinerFactory<BaseTopology>;
    return Factory::Create(t, Factory::Options(scheme, options));
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
