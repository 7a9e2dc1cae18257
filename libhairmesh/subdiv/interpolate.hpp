// SPDX-License-Identifier: Apache-2.0
// The positions of a block of layers of one run from a single Far::PrimvarRefiner::Interpolate
// call: its primvar is a vertex on every layer of the block, so OpenSubdiv computes each
// stencil's weights once and every layer gets the very operations Interpolate performs on it
// alone (set to zero, then add weight times value, in the same order), so bitwise its result.
#pragma once

#include <hairmesh/mesh.hpp>

#include <opensubdiv/far/topologyRefiner.h>

#include <cstddef>
#include <cstdint>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Where an OpenSubdiv child vertex of a run goes: an old vertex (by local index), a new vertex
// (by entry), or scratch (a child no output needs that other stencils may still read).
enum class Slot : uint8_t { Old, New, Scratch };

struct ChildSlot {
    int32_t index = 0;
    Slot kind = Slot::Scratch;
};

// Where a value lies on the n layers of a block: layer 0 at first, layer i >= 1 at
// rest + (i - 1) * stride (the first layer apart because Face Extrude numbers the second layer
// in its own order and the later ones like the second).
struct Places {
    Vec3* first;
    Vec3* rest;
    std::ptrdiff_t stride;
};

// The places of a run's base vertices and child vertices on the layers of one block.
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

    // Inlined (once per stencil term).
    template <bool InPlace> __attribute__((always_inline)) Places local(Vec3* base, int32_t l) const
    {
        if (!InPlace) {
            Vec3* p = base + std::ptrdiff_t(l) * n;
            return {p, p + 1, 1};
        }
        return {base + ids0[l], base + ids1[l], stride};
    }
    template <bool InPlace> __attribute__((always_inline)) Places base(int32_t l) const
    {
        return local<InPlace>(const_cast<Vec3*>(source), l);
    }
    template <bool InPlace> __attribute__((always_inline)) Places child(int32_t c) const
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

// Layers one Interpolate call handles at once (a block).
constexpr int32_t kBlockLayers = 8;

// Interpolates the child vertices of the refiner (refined once) on the g.n layers of a block,
// through g's places.
void interpolateBlock(const OpenSubdiv::Far::TopologyRefiner& refiner, const BlockPlaces& g);

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
