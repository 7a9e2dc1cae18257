// SPDX-License-Identifier: Apache-2.0
// The positions of a block of layers through one PrimvarRefiner::Interpolate call
// (interpolate.hpp).
#include "subdiv/interpolate.hpp"

#include <opensubdiv/far/primvarRefiner.h>

#include <array>
#include <stdexcept>
#include <utility>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace Far = OpenSubdiv::Far;

namespace {

// PrimvarRefiner's primvars for the N layers of a block (N known to the compiler, so the
// layer loops unroll). Interpolate computes one child at a time, set to zero and then its terms
// added, and reads only children computed before: so the child being computed accumulates in
// the targets, written to its places when the next one starts (and at the end), and each
// layer's value sees the operations Interpolate performs on a single layer's value.
struct SourceRef {
    Places p;
};

template <int32_t N, bool InPlace> struct LayersTargets;

template <int32_t N, bool InPlace> struct ChildRef {
    LayersTargets<N, InPlace>* t;
    int32_t c;
    void Clear(void* = nullptr) { t->start(c); }
    void AddWithWeight(const SourceRef& s, double w) { t->add(s.p, w); }
    void AddWithWeight(const ChildRef& s, double w)
    {
        t->add(t->g->template child<InPlace>(s.c), w);
    }
};

template <int32_t N, bool InPlace> struct LayersTargets {
    const BlockPlaces* g;
    int32_t current = -1;
    Vec3 acc[N];

    ChildRef<N, InPlace> operator[](int c) { return {this, c}; }
    void start(int32_t c)
    {
        finish();
        current = c;
        for (int32_t i = 0; i < N; ++i)
            acc[i] = Vec3(0.0);
    }
    // Inlined into OpenSubdiv's loops, which call it once per term.
    __attribute__((always_inline)) void add(const Places& p, double w)
    {
        acc[0] += w * *p.first;
        for (int32_t i = 1; i < N; ++i)
            acc[i] += w * p.rest[(i - 1) * p.stride];
    }
    void finish()
    {
        if (current < 0) return;
        const Places o = g->template child<InPlace>(current);
        *o.first = acc[0];
        for (int32_t i = 1; i < N; ++i)
            o.rest[(i - 1) * o.stride] = acc[i];
    }
};

template <int32_t N, bool InPlace> struct LayersSources {
    const BlockPlaces* g;
    SourceRef operator[](int l) const { return {g->base<InPlace>(l)}; }
};

template <int32_t N, bool InPlace>
void interpolateN(const Far::TopologyRefiner& refiner, const BlockPlaces& g)
{
    LayersTargets<N, InPlace> targets{&g, -1, {}};
    Far::PrimvarRefinerReal<double>(refiner).Interpolate(1, LayersSources<N, InPlace>{&g},
                                                         targets);
    targets.finish();
}

using InterpolateFn = void (*)(const Far::TopologyRefiner&, const BlockPlaces&);

template <bool InPlace, int32_t... I>
constexpr std::array<InterpolateFn, sizeof...(I)>
interpolateTable(std::integer_sequence<int32_t, I...>)
{
    return {interpolateN<I + 1, InPlace>...};
}

// interpolateN for the block's layer count, 1 to kBlockLayers.
template <bool InPlace>
void interpolateIn(const Far::TopologyRefiner& refiner, const BlockPlaces& g)
{
    static constexpr std::array<InterpolateFn, kBlockLayers> byLayers =
        interpolateTable<InPlace>(std::make_integer_sequence<int32_t, kBlockLayers>());
    if (g.n < 1 || g.n > kBlockLayers)
        throw std::logic_error("subdivide: a block of more than 8 layers");
    byLayers[g.n - 1](refiner, g);
}

} // namespace

void interpolateBlock(const Far::TopologyRefiner& refiner, const BlockPlaces& g)
{
    if (g.ids0)
        interpolateIn<true>(refiner, g);
    else
        interpolateIn<false>(refiner, g);
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
