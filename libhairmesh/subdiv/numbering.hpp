// SPDX-License-Identifier: Apache-2.0
// Ids of the new vertices of one level: per run the entries (new vertices in their order on
// every layer of the run), and per layer where that layer's new vertices start.
#pragma once

#include "subdiv/runs.hpp"

#include <cstdint>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Numbers the new vertices of a run's first layer: per bundle with split edges, in bundle
// order, its face point (Catmull-Clark, selected bundles) and then the points of its split
// edges, an edge shared by several faces once (edges are their two end vertices, as OpenSubdiv
// identifies them). below: the run under this one (its entries give the parents), or null.
void numberEntries(Run& run, const Run* below, const MeshData& m, const std::vector<uint8_t>& sel,
                   const Selection& s, const std::vector<int32_t>& descFace, bool loop);

// The size of the result and where each layer's new vertices start.
struct Numbering {
    std::vector<int32_t> newStart; // per layer + 1: new vertices of layer k from newStart[k]
    int32_t vertexCount = 0;       // of the result
    int64_t cornerCount = 0, bundleCount = 0;
};

// Throws InvalidArgument when the result would not fit 32-bit ids; checked before anything
// large is allocated.
Numbering numberLayers(const MeshData& m, const std::vector<uint8_t>& sel, const Selection& s,
                       const Runs& runs, const std::vector<int32_t>& runOf, bool loop);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh

namespace hairmesh {
namespace internal {
namespace subdiv {

// What the stages after the numbering read, fixed by then: the mesh and selection, the runs
// with their entries, the local numbering of each run's vertices, and the numbering.
struct LevelContext {
    const MeshData& m;
    const std::vector<uint8_t>& sel;
    bool loop;
    const Selection& s;
    const LayerIndex& layers;
    const Runs& runs;
    const std::vector<int32_t>& runOf;
    const std::vector<int32_t>& local;    // vertex -> local index in its run, or -1
    const std::vector<int32_t>& descFace; // face of a run's first layer -> OpenSubdiv face
    const Numbering& numbering;
};

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
