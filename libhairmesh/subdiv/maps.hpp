// SPDX-License-Identifier: Apache-2.0
// The maps of topology.hpp over the levels of one subdivide() call.
#pragma once

#include "subdiv/level.hpp"

#include <hairmesh/topology.hpp>

#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// The maps composed level by level: where the original faces and bundles went, and the
// selection of the next level.
struct ComposedMaps {
    std::vector<int32_t> faceMap;       // original face -> face of the current level
    std::vector<int32_t> bundleOffsets; // original bundle b -> bundles [o[b], o[b+1])
    explicit ComposedMaps(const MeshData& m0);
    // Follows one level of selection sel; next: the next level's selection (the children of
    // selected bundles).
    void follow(const LevelResult& r, const std::vector<uint8_t>& sel, std::vector<uint8_t>& next);
};

// The EditResult of the composed levels, except faceMap: vertex ids survive, new vertices come
// from several old ones (origin -1); a child face comes from its parent face, the first child
// is the one the parent maps to. Each array is written once, in one pass.
void buildEditResult(EditResult& result, const MeshData& m0, const LevelResult& last,
                     const std::vector<int32_t>& bundleOffsets);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
