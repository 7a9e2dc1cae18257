// SPDX-License-Identifier: Apache-2.0
// The new hair mesh's topology (docs/subdivision.md, "What it does to the topology"), built
// from the numbering alone: it does not wait for OpenSubdiv.
#pragma once

#include "subdiv/numbering.hpp"

#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Reserves the large arrays of the new mesh together (positions, parents, layers, corners), on
// huge pages (memory.hpp), before the stages below fill them.
void reserveVertexAndCornerArrays(const Numbering& n, MeshData& d);
// Old vertices keep their parents; new ones follow their entries.
void fillParents(const LevelContext& c, MeshData& d);
// Old vertices keep their layers; new ones lie on their entry's layer.
void fillLayers(const LevelContext& c, MeshData& d);
// Arities, tips, corners and offsets of the new bundles; bundleOffsets (old bundle b -> new
// bundles [o[b], o[b+1])) and faceMap (old face -> new face).
void fillBundles(const LevelContext& c, MeshData& d, std::vector<int32_t>& bundleOffsets,
                 std::vector<int32_t>& faceMap);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
