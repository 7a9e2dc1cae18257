// SPDX-License-Identifier: Apache-2.0
// Internals shared by root sampling and synthesis.
#pragma once

#include <hairmesh/strands.hpp>

#include "core/mesh_data.hpp"

namespace hairmesh {
namespace internal {

// Fill offsets, points and widths of s from its embedding (bundleIds, weights) and the mesh,
// in the arrays' own memory when it is large enough. Runs in parallel; reports progress and
// throws Error(Cancelled) when it returns false. Every allocation comes before the first write,
// so a failure to allocate (or caller-owned arrays that are too small) leaves s unchanged; from
// the first write until it returns, s is marked invalid (Strands::valid()), so a cancel leaves
// it so. After the first call on a thread it allocates nothing when the arrays are large
// enough (per-thread scratch and tables are kept).
void synthesize(Strands& s, const MeshData& m, const ProgressFn& progress);

// The library's access to the validity flag of Strands.
struct StrandsState {
    static void setValid(Strands& s, bool valid) { s.mInvalid = !valid; }
};
// The LOD order grow() gives: strand indices in bit-reversed order (lod.cpp).
void bitReversedOrder(Buffer<int32_t>& order, std::size_t N);

// Error(InvalidOperation) naming `what` when s is marked invalid.
void requireValid(const Strands& s, const char* what);

// Run body(begin, end) over [0, n) in parallel chunks, calling progress between waves from the
// calling thread. Throws Error(Cancelled) when progress returns false.
void parallelChunks(std::size_t n, std::size_t grain, const ProgressFn& progress,
                    double progressFrom, double progressTo,
                    const std::function<void(std::size_t, std::size_t)>& body);

} // namespace internal
} // namespace hairmesh

namespace hairmesh {
namespace internal {
void checkSynthesisOptions(const SynthesisOptions& o);
// The points of a strand synthesised with o, averaged over the bundles that grow strands (for
// the estimates of wisps and cylinders before they allocate).
double meanStrandPoints(const MeshData& m, const SynthesisOptions& o);
} // namespace internal
} // namespace hairmesh
