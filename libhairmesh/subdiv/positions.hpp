// SPDX-License-Identifier: Apache-2.0
// The new positions of one level: per run its stencils (recorded once when the run has several
// layers), replayed on blocks of up to kBlockLayers layers.
#pragma once

#include "subdiv/numbering.hpp"

namespace hairmesh {
namespace internal {
namespace subdiv {

// Needs every run's refiner and entries and d.positions sized; releases the refiners, slots
// and stencils. Every write has a fixed place and the arithmetic does not depend on the
// blocks, so the result is the same for any thread count.
void computePositions(const LevelContext& c, Runs& runs, MeshData& d);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
