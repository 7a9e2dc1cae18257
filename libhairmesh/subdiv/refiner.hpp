// SPDX-License-Identifier: Apache-2.0
// A run's OpenSubdiv refiner, and where each of its child vertices goes.
#pragma once

#include "subdiv/runs.hpp"

#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Builds run.refiner from the run's faces and refines it uniformly once. OpenSubdiv gets the
// whole topology (base_topology.hpp) where it is a manifold it would orient the same way, the
// face-vertices alone otherwise; the refiner is the same either way. Throws InvalidOperation
// when OpenSubdiv refuses the faces.
void buildRefiner(Run& run, bool loop);

// run.slots and run.scratchCount: where each child vertex of the refiner goes (needs the
// refiner and the entries; descFace as prepareRun set it).
void assignSlots(Run& run, const MeshData& m, const std::vector<int32_t>& descFace);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
