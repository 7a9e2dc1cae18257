// SPDX-License-Identifier: Apache-2.0
// The new positions of one level: per run, one Interpolate call per block of up to
// kBlockLayers layers (interpolate.hpp).
#pragma once

#include "subdiv/numbering.hpp"

namespace hairmesh {
namespace internal {
namespace subdiv {

// Needs every run's refiner and entries and d.positions sized; releases the refiners and
// slots. Every write has a fixed place and the arithmetic does not depend on the
// blocks, so the result is the same for any thread count.
void computePositions(const LevelContext& c, Runs& runs, MeshData& d);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
