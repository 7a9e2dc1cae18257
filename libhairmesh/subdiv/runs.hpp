// SPDX-License-Identifier: Apache-2.0
// What one subdivision level refines, and its layers grouped into runs: consecutive layers that
// are relabelled copies of the layer below share one OpenSubdiv refiner.
#pragma once

#include "core/mesh_data.hpp"
#include "subdiv/interpolate.hpp"

#include <opensubdiv/far/topologyRefiner.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// The edges one level splits and the faces OpenSubdiv sees.
struct Selection {
    bool all = true;                 // every bundle selected
    std::vector<int32_t> edgeOffset; // per bundle + 1: its edges (edge i joins corners i, i+1)
    std::vector<uint8_t> split;      // per bundle edge
    std::vector<int32_t> splitCount; // per bundle
    std::vector<uint8_t> touched;    // per vertex unless all: a corner of a selected face
    std::vector<uint8_t> included;   // per face: enters the refinement
    std::vector<int32_t> active;     // bundles with split edges (their new vertices get ids)
};

// Edges to split: all edges of selected bundles, and edges of other bundles that descend from
// the same root edges. A face enters the refinement when it is selected, has a split edge (so
// the edge gets an OpenSubdiv index) or shares a vertex with a selected face (the stencils of
// the moved vertices need their whole one-ring).
Selection chooseFaces(const MeshData& m, const std::vector<uint8_t>& sel);

// Loop needs triangles wherever its stencils reach; throws InvalidOperation otherwise.
void checkLoopTriangles(const MeshData& m, const std::vector<uint8_t>& sel, const Selection& s);

// Vertices by layer, ascending ids within a layer.
struct LayerIndex {
    std::vector<int32_t> start;    // per layer + 1
    std::vector<int32_t> vertices; // layer by layer
};

// The vertices of the root layer only (start has 2 entries), which is all the first run needs.
LayerIndex rootLayer(const MeshData& m);
LayerIndex sortByLayer(const MeshData& m, int32_t layers);

struct Run {
    int32_t k0 = 0, k1 = 0; // layers k0..k1
    // OpenSubdiv's input: the included faces of layer k0 in bundle order, their vertices
    // numbered compactly in ascending id order; higher layers follow through the parents.
    std::vector<int32_t> vertsPerFace, faceVerts, faceStart;
    std::vector<int32_t> localVertex; // local index -> vertex id on layer k0
    // Per layer above k0: every vertex's id is its parent's plus step[k - k0] (stepUniform),
    // as Face Extrude of all tips numbers them. Over such layers positions are read and
    // written in place, else gathered into and scattered from buffers.
    std::vector<std::ptrdiff_t> step;
    std::vector<uint8_t> stepUniform;
    // New vertices, the same order on every layer: entry j on layer k has id newStart[k] + j
    // and, above k0, parent newStart[k - 1] + j.
    std::vector<int32_t> entryBundle; // per entry: its bundle
    std::vector<int32_t> entryEdge;   // per entry: the bundle's edge i, or -1 for the face point
    std::vector<uint8_t> entrySmooth; // per edge entry: used by a selected face (else midpoint)
    std::vector<int32_t> parentBelow; // per entry, when k0 > 0: entry on layer k0 - 1
    std::vector<int32_t> faceEntry;   // per OpenSubdiv face: entry of its face point, or -1
    std::vector<int32_t> edgeEntry;   // per face corner (faceStart): entry of edge i, or -1
    std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> refiner;
    std::vector<ChildSlot> slots; // per OpenSubdiv child vertex
    int32_t scratchCount = 0;

    bool refined() const { return !vertsPerFace.empty(); }
};

// A deque: runs added later never move the first one, which is refined while they are found.
using Runs = std::deque<Run>;

// Splits layers 1.. into runs after runs[0] (which starts at the root layer): a layer joins the
// run below when it copies the layer below (same bundles and included faces, every vertex
// below with exactly one child). runOf: the run of each layer.
void findRuns(const MeshData& m, const Selection& s, const LayerIndex& layers, Runs& runs,
              std::vector<int32_t>& runOf);

// A run's OpenSubdiv input from the included faces of layer k0 and that layer's vertices
// [first, last) of layers.vertices. Sets local (vertex -> local index) for them and descFace
// (face -> OpenSubdiv face) for the faces of layer k0.
void prepareRun(Run& run, const MeshData& m, const Selection& s, const int32_t* first,
                const int32_t* last, std::vector<int32_t>& local, std::vector<int32_t>& descFace);

// The layers above each run's first: their local numbering (through the parents), how their
// ids step, and finite positions (checked in layer order, before any is used).
void followUpperLayers(const MeshData& m, const LayerIndex& layers, Runs& runs,
                       std::vector<int32_t>& local);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
