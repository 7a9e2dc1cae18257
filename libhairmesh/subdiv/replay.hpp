// SPDX-License-Identifier: Apache-2.0
// OpenSubdiv's stencils, recorded once per run of layers and replayed on each layer of the run
// with the very operations of Far::PrimvarRefiner::Interpolate (so bitwise its result).
#pragma once

#include "subdiv/memory.hpp"

#include <hairmesh/mesh.hpp>

#include <opensubdiv/far/topologyRefiner.h>

#include <cstddef>
#include <cstdint>

namespace hairmesh {
namespace internal {
namespace subdiv {

// One Interpolate call with a primvar that notes, for every child vertex in the order
// PrimvarRefiner computes them, the weights and what they apply to (a vertex of the base
// level, or a child computed before: the face points). Replaying the record on a layer
// performs the operations Interpolate would (set to zero, then add weight times value, in the
// same order), while the weights are computed once per run instead of once per layer.
struct Stencils {
    Buffer<int32_t> start; // per stencil, + 1: its terms
    Buffer<int32_t> child; // per stencil: the child vertex it computes
    Buffer<int32_t> term;  // base vertex l, or ~c for child c
    Buffer<double> weight; // per term
    int32_t split = 0;     // stencils before split read no children; later ones only
                           // children before split (else split is 0 and replay is serial)
};

// Records the stencils of a refiner refined once (layer: for the message of a too large one).
void recordStencils(const OpenSubdiv::Far::TopologyRefiner& refiner, int32_t layer,
                    Stencils& out);

// Where an OpenSubdiv child vertex of a run goes: an old vertex (by local index), a new vertex
// (by entry), or scratch (a child no output needs that other stencils may still read).
enum class Slot : uint8_t { Old, New, Scratch };

struct ChildSlot {
    int32_t index = 0;
    Slot kind = Slot::Scratch;
};

// Where a value lies on the n layers of a replay: layer 0 at first, layer i >= 1 at
// rest + (i - 1) * stride (the first layer apart because Face Extrude numbers the second layer
// in its own order and the later ones like the second).
struct Places {
    Vec3* first;
    Vec3* rest;
    std::ptrdiff_t stride;
};

// The places of a run's base vertices and child vertices on the layers of one replay block.
// Base and old vertices lie in place (ids0, ids1: their ids on the block's first two layers,
// later layers `stride` further each) or, without ids, in buffers holding the n layers of each
// local vertex contiguously.
struct BlockPlaces {
    int32_t n = 1;
    const int32_t* ids0 = nullptr;
    const int32_t* ids1 = nullptr;
    std::ptrdiff_t stride = 1;
    const Vec3* source = nullptr; // base vertices
    Vec3* old = nullptr;          // their children (vertex points), the same layout
    const ChildSlot* slots = nullptr;
    Vec3* fresh = nullptr; // entry j at fresh + j, the next layer freshStride further
    std::ptrdiff_t freshStride = 0;
    Vec3* scratch = nullptr; // scratch s at scratch + s * n

    template <bool InPlace> Places local(Vec3* base, int32_t l) const
    {
        if (!InPlace) {
            Vec3* p = base + std::ptrdiff_t(l) * n;
            return {p, p + 1, 1};
        }
        return {base + ids0[l], base + ids1[l], stride};
    }
    template <bool InPlace> Places base(int32_t l) const
    {
        return local<InPlace>(const_cast<Vec3*>(source), l);
    }
    template <bool InPlace> Places child(int32_t c) const
    {
        const ChildSlot s = slots[c];
        switch (s.kind) {
        case Slot::Old:
            return local<InPlace>(old, s.index);
        case Slot::New:
            return {fresh + s.index, fresh + s.index + freshStride, freshStride};
        default: {
            Vec3* p = scratch + std::ptrdiff_t(s.index) * n;
            return {p, p + 1, 1};
        }
        }
    }
};

// Layers one replay handles at once (their accumulators fit the registers).
constexpr int32_t kBlockLayers = 8;

// Stencils [q0, q1) on the g.n layers of a block.
void replay(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1);

// The whole record on a block: face points first, then (in parallel over stencils within each
// group) the points that read them. Every write has a fixed place and the arithmetic does not
// depend on the grouping, so the result is the same for any thread count.
void replayBlock(const Stencils& st, const BlockPlaces& g);

// A single layer needs no record: PrimvarRefiner interpolates in place, through the same places
// and with the same operations as a replay (g.n is 1, in place).
void interpolateLayer(const OpenSubdiv::Far::TopologyRefiner& refiner, const BlockPlaces& g);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
