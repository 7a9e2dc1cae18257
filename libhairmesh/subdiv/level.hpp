// SPDX-License-Identifier: Apache-2.0
// One level of subdivision of the selected bundles of a mesh (docs/subdivision.md).
#pragma once

#include "core/mesh_data.hpp"

#include <hairmesh/subdiv.hpp>

#include <functional>
#include <memory>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

struct LevelResult {
    std::unique_ptr<MeshData> data;
    std::vector<int32_t> faceMap;       // old face -> new face
    std::vector<int32_t> bundleOffsets; // old bundle b -> new bundles [o[b], o[b+1])
    int32_t vertexCount = 0;            // of data (whose vertex arrays may still be filling)
};

// Work done while OpenSubdiv refines a level; it sees the level's topology (not positions).
using Alongside = std::function<void(const LevelResult&)>;

// The level's new hair mesh; sel: per bundle, 1 when selected. Throws Error as subdivide().
LevelResult refineLevel(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme,
                        const Alongside& alongside);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
