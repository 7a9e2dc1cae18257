// SPDX-License-Identifier: Apache-2.0
// Recording OpenSubdiv's stencils and replaying them on the layers of a run (replay.hpp).
#include "subdiv/replay.hpp"

#include <opensubdiv/far/primvarRefiner.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace Far = OpenSubdiv::Far;

namespace {

// The recording primvar. Besides the terms it notes which stencils read children and which
// children they read, for Stencils::split.
struct Recorder {
    Stencils* s;
    std::vector<int32_t> order; // child -> its stencil, or unset
    int32_t firstReading = std::numeric_limits<int32_t>::max();
    int32_t lastRead = -1;
    static constexpr int32_t kUnset = std::numeric_limits<int32_t>::max();
};

struct RecordSource {
    int32_t l;
};

struct RecordTarget {
    Recorder* r;
    int32_t c;
    void Clear(void* = nullptr)
    {
        Stencils& s = *r->s;
        r->order[c] = int32_t(s.child.size());
        s.start.push(int32_t(s.term.size()));
        s.child.push(c);
    }
    void AddWithWeight(const RecordSource& x, double w)
    {
        r->s->term.push(x.l);
        r->s->weight.push(w);
    }
    void AddWithWeight(const RecordTarget& x, double w)
    {
        // A child not computed yet (never the case with PrimvarRefiner) makes replay serial.
        r->firstReading = std::min(r->firstReading, int32_t(r->s->child.size()) - 1);
        r->lastRead = std::max(r->lastRead, r->order[x.c]);
        r->s->term.push(~x.c);
        r->s->weight.push(w);
    }
};

struct RecordSources {
    RecordSource operator[](int l) const { return {l}; }
};

struct RecordTargets {
    Recorder* r;
    RecordTarget operator[](int c) const { return {r, c}; }
};

// Stencils [q0, q1) of a run on the N layers of one block (N known to the compiler, so the
// accumulators stay in registers).
template <int32_t N, bool InPlace>
void replayN(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1)
{
    Vec3 acc[N];
    for (int32_t q = q0; q < q1; ++q) {
        for (int32_t i = 0; i < N; ++i)
            acc[i] = Vec3(0.0);
        for (int32_t t = st.start[q]; t < st.start[q + 1]; ++t) {
            const int32_t x = st.term[t];
            const double w = st.weight[t];
            const Places p = x >= 0 ? g.base<InPlace>(x) : g.child<InPlace>(~x);
            acc[0] += w * *p.first;
            for (int32_t i = 1; i < N; ++i)
                acc[i] += w * p.rest[(i - 1) * p.stride];
        }
        const Places o = g.child<InPlace>(st.child[q]);
        *o.first = acc[0];
        for (int32_t i = 1; i < N; ++i)
            o.rest[(i - 1) * o.stride] = acc[i];
    }
}

using ReplayFn = void (*)(const Stencils&, const BlockPlaces&, int32_t, int32_t);

template <bool InPlace, int32_t... I>
constexpr std::array<ReplayFn, sizeof...(I)> replayTable(std::integer_sequence<int32_t, I...>)
{
    return {replayN<I + 1, InPlace>...};
}

// replayN for the block's layer count, 1 to kBlockLayers.
template <bool InPlace>
void replayIn(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1)
{
    static constexpr std::array<ReplayFn, kBlockLayers> byLayers =
        replayTable<InPlace>(std::make_integer_sequence<int32_t, kBlockLayers>());
    if (g.n < 1 || g.n > kBlockLayers)
        throw std::logic_error("subdivide: a replay block of more than 8 layers");
    byLayers[g.n - 1](st, g, q0, q1);
}

// PrimvarRefiner's primvar for a single layer: the value at a place.
struct PointRef {
    Vec3* p;
    void Clear(void* = nullptr) { *p = Vec3(0.0); }
    void AddWithWeight(const PointRef& s, double w) { *p += w * *s.p; }
};

struct LayerSources {
    const BlockPlaces* g;
    PointRef operator[](int l) const { return {g->base<true>(l).first}; }
};

struct LayerTargets {
    const BlockPlaces* g;
    PointRef operator[](int c) const { return {g->child<true>(c).first}; }
};

} // namespace

void recordStencils(const Far::TopologyRefiner& refiner, int32_t layer, Stencils& st)
{
    const std::size_t children = std::size_t(refiner.GetLevel(1).GetNumVertices());
    // Terms: face points read their face's vertices, edge points their two vertices and the
    // faces' points or vertices, vertex points themselves and their edges' and faces' neighbours.
    const Far::TopologyLevel& base = refiner.GetLevel(0);
    const std::size_t faceVerts = std::size_t(base.GetNumFaceVertices());
    const std::size_t edges = std::size_t(base.GetNumEdges());
    const std::size_t terms = 3 * faceVerts + 4 * edges + std::size_t(base.GetNumVertices());
    if (terms > std::size_t(std::numeric_limits<int32_t>::max()))
        throw Error(ErrorCode::InvalidArgument, "subdivide: layer " + std::to_string(layer) +
                                                    " has too many faces for one refinement");
    st.term.reserve(terms);
    st.weight.reserve(st.term.capacity);
    st.start.reserve(children + 1);
    st.child.reserve(children);
    Recorder recorder{&st, std::vector<int32_t>(children, Recorder::kUnset)};
    RecordTargets targets{&recorder};
    Far::PrimvarRefinerReal<double>(refiner).Interpolate(1, RecordSources(), targets);
    st.start.push(int32_t(st.term.size()));
    // Stencils before the first one that reads a child compute every child read.
    st.split = recorder.lastRead < recorder.firstReading ? recorder.firstReading : 0;
    if (recorder.firstReading == std::numeric_limits<int32_t>::max())
        st.split = int32_t(st.child.size()); // no stencil reads a child
}

void replay(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1)
{
    if (g.ids0)
        replayIn<true>(st, g, q0, q1);
    else
        replayIn<false>(st, g, q0, q1);
}

void replayBlock(const Stencils& st, const BlockPlaces& g)
{
    const int32_t S = int32_t(st.child.size());
    if (st.split == 0) return replay(st, g, 0, S);
    const int32_t grain = 4096;
    auto part = [&](const tbb::blocked_range<int32_t>& q) { replay(st, g, q.begin(), q.end()); };
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, st.split, grain), part);
    tbb::parallel_for(tbb::blocked_range<int32_t>(st.split, S, grain), part);
}

void interpolateLayer(const Far::TopologyRefiner& refiner, const BlockPlaces& g)
{
    LayerTargets targets{&g};
    Far::PrimvarRefinerReal<double>(refiner).Interpolate(1, LayerSources{&g}, targets);
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
