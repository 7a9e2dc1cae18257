// SPDX-License-Identifier: Apache-2.0
// The base level of a run handed to OpenSubdiv whole (every relation, not only the
// face-vertices), so that its factory skips completing the topology itself.
#pragma once

#include <opensubdiv/far/topologyRefiner.h>

#include <cstdint>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Every relation of a base level, in the orders OpenSubdiv's own completion from the
// face-vertices gives them (the stencils add their terms in these orders, so the positions
// depend on them): edges numbered as first met walking the faces and their corners, with the
// end vertices in that first face's order; an edge's faces ascending; a vertex's faces and
// edges in rotational order around it, from its edge leaving it in its lowest face when
// interior, from its boundary edge that leaves it in its face otherwise, over the edge
// entering it in that face to the next face.
struct BaseTopology {
    int32_t vertexCount = 0, faceCount = 0, edgeCount = 0;
    const int32_t* faceStart = nullptr; // per face + 1: its corners
    const int32_t* faceVerts = nullptr; // per corner
    std::vector<int32_t> faceEdges;     // per corner: the edge from it to the next corner
    std::vector<int32_t> edgeVerts;     // 2 per edge
    std::vector<int32_t> edgeFaces;     // 2 per edge (the second -1 on a boundary)
    std::vector<uint16_t> edgeInFace;   // 2 per edge: its index in each face
    std::vector<int32_t> vertexStart;   // per vertex + 1: its faces; its edges start at + vertex
    std::vector<int32_t> vertexFaces;   // rotational order
    std::vector<uint16_t> vertexInFace; // the vertex's corner index in each face
    std::vector<int32_t> vertexEdges;   // rotational order (one more than faces on a boundary)
    std::vector<int32_t> vertexEdgeCount;
};

// Fills t for the faces (CSR: faceStart, faceVerts); false where OpenSubdiv would mark some
// edge or vertex non-manifold (a degenerate or repeated edge, an edge of more than two faces or
// of two faces running it the same way, a vertex whose faces do not form one fan), or exceed
// its valence limit. Then only OpenSubdiv's own completion gives the same refiner.
bool buildBaseTopology(BaseTopology& t, int32_t vertexCount, int32_t faceCount,
                       const int32_t* faceStart, const int32_t* faceVerts);

// A refiner of the base level t (the factory's checks and tags as for any input), or null
// where OpenSubdiv refuses it.
OpenSubdiv::Far::TopologyRefiner* createRefiner(const BaseTopology& t,
                                                OpenSubdiv::Sdc::SchemeType scheme,
                                                OpenSubdiv::Sdc::Options options);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
