// Catmull-Clark and Loop subdivision of bundles (subdiv.hpp; rules in docs/subdivision.md).
//
// One level: the faces of a layer that the stencils need go into an OpenSubdiv topology, refined
// uniformly once; positions come from Far::PrimvarRefiner. Consecutive layers that are
// relabelled copies of the layer below (a run) share one refiner, and PrimvarRefiner's stencils
// are recorded once per run (one Interpolate call) and replayed on every layer of the run,
// several layers per pass, with the same arithmetic as Interpolate (so bitwise its result).
//
// The child topology is built here, without waiting for OpenSubdiv (so the two overlap): corner
// i of a bundle descends from corner i on the layer below, so edge i of the bundle's face on
// layer k+1 descends from edge i on layer k, and the new vertex of that edge gets the new vertex
// of the lower edge as its parent. Face points descend from face points of the same bundle and
// vertex points keep the old vertex id, so the parent relation stays one-to-many and child face
// c corresponds across layers. Edges are identified by their two end vertices, as OpenSubdiv
// identifies them.
#include "core/mesh_data.hpp"

#include <hairmesh/subdiv.hpp>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <unordered_set>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hairmesh {

using internal::MeshData;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

// Reserves room for n elements of a large array that is about to be written once, and on Linux
// asks for transparent huge pages (for the whole 2 MiB pages inside it) before the first touch:
// faulting in fresh 4 KiB pages was about a fifth of the run time, and huge pages fault the
// 19 MB position array in two to four times faster.
template <class T> void reserveLarge(std::vector<T>& v, std::size_t n)
{
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const std::uintptr_t huge = std::uintptr_t(1) << 21;
    const std::uintptr_t begin = (std::uintptr_t(v.data()) + huge - 1) & ~(huge - 1);
    const std::uintptr_t end = (std::uintptr_t(v.data()) + n * sizeof(T)) & ~(huge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

// An internal array that is written before it is read: no zero-filling, an inlined append.
template <class T> struct Buffer {
    std::unique_ptr<T[]> data;
    std::size_t count = 0, capacity = 0;
    void reserve(std::size_t n)
    {
        if (n <= capacity) return;
        std::unique_ptr<T[]> grown(new T[n]);
        std::copy(data.get(), data.get() + count, grown.get());
        data = std::move(grown);
        capacity = n;
    }
    void push(T v)
    {
        if (count == capacity) reserve(std::max<std::size_t>(1024, 2 * capacity));
        data[count++] = v;
    }
    std::size_t size() const { return count; }
    T operator[](std::size_t i) const { return data[i]; }
};

// OpenSubdiv's stencils, recorded: one Interpolate call with a primvar that notes, for every
// child vertex in the order PrimvarRefiner computes them, the weights and what they apply to (a
// vertex of the base level, or a child computed before: the face points). Replaying the record
// on a layer performs the very operations Interpolate would (set to zero, then add weight times
// value, in the same order), so the positions are bitwise those of PrimvarRefiner, while the
// weights are computed once per run instead of once per layer.
struct Stencils {
    Buffer<int32_t> start; // per stencil, + 1: its terms
    Buffer<int32_t> child; // per stencil: the child vertex it computes
    Buffer<int32_t> term;  // base vertex l, or ~c for child c
    Buffer<double> weight; // per term
    int32_t split = 0;     // stencils before split read no children; later ones only
                           // children before split (else split is 0 and replay is serial)
};

struct RecordSource {
    int32_t l;
};

struct RecordTarget {
    Stencils* s;
    int32_t c;
    void Clear(void* = nullptr)
    {
        s->start.push(int32_t(s->term.size()));
        s->child.push(c);
    }
    void AddWithWeight(const RecordSource& x, double w)
    {
        s->term.push(x.l);
        s->weight.push(w);
    }
    void AddWithWeight(const RecordTarget& x, double w)
    {
        s->term.push(~x.c);
        s->weight.push(w);
    }
};

struct RecordSources {
    RecordSource operator[](int l) const { return {l}; }
};

struct RecordTargets {
    Stencils* s;
    RecordTarget operator[](int c) const { return {s, c}; }
};

// Where an OpenSubdiv child vertex of a run goes: an old vertex (by local index), a new vertex
// (by entry), or scratch (a child no output needs that other stencils may still read).
enum class Slot : uint8_t { Old, New, Scratch };

struct ChildSlot {
    int32_t index = 0;
    Slot kind = Slot::Scratch;
};

// Layers that are relabelled copies of the layer below (same bundles, every vertex below with
// exactly one child) have the same refinement; one OpenSubdiv refiner serves such a run.
struct Run {
    int32_t k0 = 0, k1 = 0; // layers k0..k1
    // OpenSubdiv's input: the included faces of layer k0 in bundle order, their vertices
    // numbered compactly in ascending id order; higher layers follow through the parents.
    std::vector<int32_t> vertsPerFace, faceVerts, faceStart;
    std::vector<int32_t> localVertex; // local index -> vertex id on layer k0
    // Per layer above k0: every vertex's id is its parent's plus step[k - k0] (stepUniform),
    // as Face Extrude of all tips numbers them. Over such layers positions are read and
    // written in place, else gathered into and scattered from buffers.
    std::vector<std::ptrdiff_t> step;
    std::vector<uint8_t> stepUniform;
    // New vertices, the same order on every layer: entry j on layer k has id newStart[k] + j
    // and, above k0, parent newStart[k - 1] + j.
    std::vector<int32_t> entryBundle; // per entry: its bundle
    std::vector<int32_t> entryEdge;   // per entry: the bundle's edge i, or -1 for the face point
    std::vector<uint8_t> entrySmooth; // per edge entry: used by a selected face (else midpoint)
    std::vector<int32_t> parentBelow; // per entry, when k0 > 0: entry on layer k0 - 1
    std::vector<int32_t> faceEntry;   // per OpenSubdiv face: entry of its face point, or -1
    std::vector<int32_t> edgeEntry;   // per face corner (faceStart): entry of edge i, or -1
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::vector<ChildSlot> slots; // per OpenSubdiv child vertex
    int32_t scratchCount = 0;
    Stencils stencils;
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

template <bool InPlace>
void replayIn(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1)
{
    switch (g.n) {
    case 1:
        return replayN<1, InPlace>(st, g, q0, q1);
    case 2:
        return replayN<2, InPlace>(st, g, q0, q1);
    case 3:
        return replayN<3, InPlace>(st, g, q0, q1);
    case 4:
        return replayN<4, InPlace>(st, g, q0, q1);
    case 5:
        return replayN<5, InPlace>(st, g, q0, q1);
    case 6:
        return replayN<6, InPlace>(st, g, q0, q1);
    case 7:
        return replayN<7, InPlace>(st, g, q0, q1);
    case 8:
        return replayN<8, InPlace>(st, g, q0, q1);
    default:
        throw std::logic_error("subdivide: a replay block of more than 8 layers");
    }
}

// A single layer needs no record: PrimvarRefiner interpolates in place, through the same places
// and with the same operations as a replay.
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

void replay(const Stencils& st, const BlockPlaces& g, int32_t q0, int32_t q1)
{
    if (g.ids0)
        replayIn<true>(st, g, q0, q1);
    else
        replayIn<false>(st, g, q0, q1);
}

struct LevelResult {
    std::unique_ptr<MeshData> data;
    std::vector<int32_t> faceMap;       // old face -> new face
    std::vector<int32_t> bundleOffsets; // old bundle b -> new bundles [o[b], o[b+1])
    int32_t vertexCount = 0;            // of data (whose vertex arrays may still be filling)
};

// Work done while OpenSubdiv refines a level; it sees the level's topology (not positions).
using Alongside = std::function<void(const LevelResult&)>;

uint64_t edgeKey(int32_t a, int32_t b)
{
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// Numbers the new vertices of a run's first layer: per bundle with split edges, in bundle
// order, its face point (Catmull-Clark, selected bundles) and then the points of its split
// edges, an edge shared by several faces once (edges are their two end vertices).
void numberEntries(Run& run, const Run* below, const MeshData& m, const std::vector<uint8_t>& sel,
                   const std::vector<int32_t>& active, const std::vector<uint8_t>& split,
                   const std::vector<int32_t>& edgeOffset, const std::vector<int32_t>& descFace,
                   bool loop)
{
    const int32_t k0 = run.k0;
    run.faceEntry.assign(run.vertsPerFace.size(), -1);
    run.edgeEntry.assign(run.faceVerts.size(), -1);
    // The split corners of layer k0 (face corner i stands for edge i), in numbering order.
    std::vector<int32_t> corner, lo, hi;
    corner.reserve(run.faceVerts.size());
    lo.reserve(run.faceVerts.size());
    hi.reserve(run.faceVerts.size());
    for (int32_t b : active) {
        if (m.tip[b] < k0) continue;
        const int32_t df = descFace[m.faceOffset[b] + k0];
        const int32_t a = m.arity[b];
        const int32_t* fv = run.faceVerts.data() + run.faceStart[df];
        for (int32_t i = 0; i < a; ++i) {
            if (!split[edgeOffset[b] + i]) continue;
            const int32_t u = fv[i], w = fv[i + 1 == a ? 0 : i + 1];
            corner.push_back(run.faceStart[df] + i);
            lo.push_back(std::min(u, w));
            hi.push_back(std::max(u, w));
        }
    }
    // first[e]: the first split corner with e's end vertices (buckets by the lower vertex, in
    // numbering order, so the first match in e's bucket is that corner; buckets hold a vertex's
    // edges, a handful).
    const int32_t E = int32_t(corner.size());
    std::vector<int32_t> bucketStart(std::size_t(run.localVertex.size()) + 1, 0), bucket(E),
        first(E);
    for (int32_t e = 0; e < E; ++e)
        ++bucketStart[lo[e] + 1];
    for (std::size_t l = 0; l + 1 < bucketStart.size(); ++l)
        bucketStart[l + 1] += bucketStart[l];
    {
        std::vector<int32_t> fill(bucketStart.begin(), bucketStart.end() - 1);
        for (int32_t e = 0; e < E; ++e)
            bucket[fill[lo[e]]++] = e;
    }
    for (int32_t e = 0; e < E; ++e) {
        const int32_t* q = bucket.data() + bucketStart[lo[e]];
        while (hi[*q] != hi[e]) // stops at e itself at the latest
            ++q;
        first[e] = *q;
    }
    const std::size_t entries = run.vertsPerFace.size() + std::size_t(E);
    run.entryBundle.reserve(entries);
    run.entryEdge.reserve(entries);
    run.entrySmooth.reserve(entries);
    if (below) run.parentBelow.reserve(entries);

    int32_t e = 0;
    for (int32_t b : active) {
        if (m.tip[b] < k0) continue;
        const int32_t df = descFace[m.faceOffset[b] + k0];
        const int32_t dfBelow = below ? descFace[m.faceOffset[b] + below->k0] : -1;
        if (sel[b] && !loop) {
            run.faceEntry[df] = int32_t(run.entryBundle.size());
            run.entryBundle.push_back(b);
            run.entryEdge.push_back(-1);
            run.entrySmooth.push_back(1);
            if (below) run.parentBelow.push_back(below->faceEntry[dfBelow]);
        }
        for (int32_t i = 0; i < m.arity[b]; ++i) {
            if (!split[edgeOffset[b] + i]) continue;
            int32_t j;
            if (first[e] == e) {
                j = int32_t(run.entryBundle.size());
                run.entryBundle.push_back(b);
                run.entryEdge.push_back(i);
                run.entrySmooth.push_back(0);
                if (below)
                    run.parentBelow.push_back(below->edgeEntry[below->faceStart[dfBelow] + i]);
            } else {
                j = run.edgeEntry[corner[first[e]]];
            }
            run.edgeEntry[run.faceStart[df] + i] = j;
            if (sel[b]) run.entrySmooth[j] = 1;
            ++e;
        }
    }
}

// The refiner of a run.
void buildRefiner(Run& run, bool loop)
{
    Sdc::Options sdcOptions;
    sdcOptions.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    const Factory::Options options(loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdcOptions);
    Far::TopologyDescriptor desc;
    desc.numVertices = int(run.localVertex.size());
    desc.numFaces = int(run.vertsPerFace.size());
    desc.numVertsPerFace = run.vertsPerFace.data();
    desc.vertIndicesPerFace = run.faceVerts.data();
    run.refiner.reset(Factory::Create(desc, options));
    if (!run.refiner)
        throw Error(ErrorCode::InvalidOperation,
                    "subdivide: OpenSubdiv refused the topology of layer " +
                        std::to_string(run.k0));
    run.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
}

// The stencils of a run's refiner, recorded (for runs of several layers).
void recordStencils(Run& run)
{
    Stencils& st = run.stencils;
    const std::size_t children = std::size_t(run.refiner->GetLevel(1).GetNumVertices());
    // Terms: face points read their face's vertices, edge points their two vertices and the
    // faces' points or vertices, vertex points themselves and their edges' and faces' neighbours.
    const Far::TopologyLevel& base = run.refiner->GetLevel(0);
    const std::size_t faceVerts = std::size_t(base.GetNumFaceVertices());
    const std::size_t edges = std::size_t(base.GetNumEdges());
    const std::size_t terms = 3 * faceVerts + 4 * edges + std::size_t(base.GetNumVertices());
    if (terms > std::size_t(std::numeric_limits<int32_t>::max()))
        throw Error(ErrorCode::InvalidArgument, "subdivide: layer " + std::to_string(run.k0) +
                                                    " has too many faces for one refinement");
    st.term.reserve(terms);
    st.weight.reserve(st.term.capacity);
    st.start.reserve(children + 1);
    st.child.reserve(children);
    RecordTargets targets{&st};
    Far::PrimvarRefinerReal<double>(*run.refiner).Interpolate(1, RecordSources(), targets);
    st.start.push(int32_t(st.term.size()));
    // Stencils before the first one that reads a child compute every child read.
    const int32_t S = int32_t(st.child.size());
    std::vector<int32_t> order(children, S);
    for (int32_t q = 0; q < S; ++q)
        order[st.child[q]] = q;
    int32_t firstReading = S, lastRead = -1;
    for (int32_t q = 0; q < S; ++q)
        for (int32_t t = st.start[q]; t < st.start[q + 1]; ++t)
            if (st.term[t] < 0) {
                firstReading = std::min(firstReading, q);
                lastRead = std::max(lastRead, order[~st.term[t]]);
            }
    st.split = lastRead < firstReading ? firstReading : 0;
}

// Where each child vertex of a run's refiner goes (needs the refiner and the entries).
void assignSlots(Run& run, const MeshData& m, const std::vector<int32_t>& descFace)
{
    const Far::TopologyLevel& base = run.refiner->GetLevel(0);
    run.slots.assign(run.refiner->GetLevel(1).GetNumVertices(), ChildSlot());
    for (int32_t l = 0; l < int32_t(run.localVertex.size()); ++l) {
        const int32_t c = base.GetVertexChildVertex(l);
        if (c >= 0) run.slots[c] = {l, Slot::Old};
    }
    for (int32_t j = 0; j < int32_t(run.entryBundle.size()); ++j) {
        const int32_t df = descFace[m.faceOffset[run.entryBundle[j]] + run.k0];
        const int32_t i = run.entryEdge[j];
        const int32_t c =
            i < 0 ? base.GetFaceChildVertex(df) : base.GetEdgeChildVertex(base.GetFaceEdges(df)[i]);
        if (c >= 0) run.slots[c] = {j, Slot::New};
    }
    for (ChildSlot& s : run.slots)
        if (s.kind == Slot::Scratch) s.index = run.scratchCount++;
}

// One level of subdivision of the selected bundles of m.
LevelResult refineOnce(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme,
                       const Alongside& alongside)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t V = int32_t(m.positions.size());
    const int32_t F = m.faceOffset[B];
    const bool loop = scheme == SubdivScheme::Loop;
    bool all = true;
    for (int32_t b = 0; b < B; ++b)
        all = all && sel[b];
    int32_t maxTip = 0;
    for (int32_t b = 0; b < B; ++b)
        maxTip = std::max(maxTip, m.tip[b]);
    const int32_t L = maxTip + 1;

    // Edges to split, per bundle edge (edge i joins corners i and i+1): all edges of selected
    // bundles, and edges of other bundles that descend from the same root edges.
    std::vector<int32_t> edgeOffset(B + 1, 0);
    for (int32_t b = 0; b < B; ++b)
        edgeOffset[b + 1] = edgeOffset[b] + m.arity[b];
    std::vector<uint8_t> split(edgeOffset[B], all ? 1 : 0);
    std::vector<int32_t> splitCount(B, 0);
    std::vector<uint8_t> touched; // corners of selected faces (all layers)
    std::vector<uint8_t> included(F, all ? 1 : 0);
    if (all) {
        for (int32_t b = 0; b < B; ++b)
            splitCount[b] = m.arity[b];
    } else {
        std::unordered_set<uint64_t> rootEdges;
        touched.assign(V, 0);
        for (int32_t b = 0; b < B; ++b) {
            if (!sel[b]) continue;
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i)
                rootEdges.insert(edgeKey(f0[i], f0[(i + 1) % a]));
            for (int64_t c = m.cornerOffset[b]; c < m.cornerOffset[b + 1]; ++c)
                touched[m.corners[c]] = 1;
        }
        for (int32_t b = 0; b < B; ++b) {
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i) {
                bool s = sel[b] || rootEdges.count(edgeKey(f0[i], f0[(i + 1) % a])) != 0;
                split[edgeOffset[b] + i] = s;
                splitCount[b] += s;
            }
            // A face enters the refinement when it is selected, has a split edge (so the edge
            // gets an OpenSubdiv index) or shares a vertex with a selected face (the stencils of
            // the moved vertices need their whole one-ring).
            for (int32_t k = 0; k <= m.tip[b]; ++k) {
                bool in = sel[b] || splitCount[b] > 0;
                const int32_t* f = m.face(b, k);
                for (int32_t i = 0; i < a && !in; ++i)
                    in = touched[f[i]] != 0;
                included[m.faceOffset[b] + k] = in;
            }
        }
    }

    // Loop needs triangles wherever its stencils reach.
    if (loop) {
        for (int32_t b = 0; b < B; ++b) {
            if (m.arity[b] == 3) continue;
            if (sel[b])
                throw Error(ErrorCode::InvalidOperation,
                            "subdivide: bundle " + std::to_string(b) + " has faces of " +
                                std::to_string(m.arity[b]) +
                                " corners; Loop subdivision needs triangles (use Catmull-Clark)");
            for (int32_t k = 0; k <= m.tip[b]; ++k)
                if (included[m.faceOffset[b] + k])
                    throw Error(
                        ErrorCode::InvalidOperation,
                        "subdivide: bundle " + std::to_string(b) + " (faces of " +
                            std::to_string(m.arity[b]) +
                            " corners) shares a vertex with the selection on layer " +
                            std::to_string(k) +
                            "; Loop subdivision needs triangles around the selected bundles");
        }
    }

    // OpenSubdiv's input per run: the included faces of its first layer k0 in bundle order, their
    // vertices (those of layer k0 in [vertices, verticesEnd) of byLayer, ascending ids) numbered
    // compactly; descFace is set for the faces of layer k0.
    std::vector<int32_t> byLayer(V);
    std::vector<int32_t> local(V, -1);
    std::vector<int32_t> descFace(F, -1);
    auto prepareRun = [&](Run& run, int32_t vertices, int32_t verticesEnd) {
        const int32_t k0 = run.k0;
        int32_t faceCount = 0, cornerCount = 0;
        for (int32_t b = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i)
                local[f[i]] = 0;
            ++faceCount;
            cornerCount += m.arity[b];
        }
        run.localVertex.reserve(std::size_t(verticesEnd - vertices));
        for (int32_t j = vertices; j < verticesEnd; ++j) {
            const int32_t v = byLayer[j];
            if (local[v] < 0) continue;
            local[v] = int32_t(run.localVertex.size());
            run.localVertex.push_back(v);
        }
        run.vertsPerFace.resize(faceCount);
        run.faceVerts.resize(cornerCount);
        run.faceStart.resize(std::size_t(faceCount) + 1);
        int32_t* faceVerts = run.faceVerts.data();
        for (int32_t b = 0, df = 0, c = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            descFace[m.faceOffset[b] + k0] = df;
            run.vertsPerFace[df] = m.arity[b];
            run.faceStart[df] = c;
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i)
                faceVerts[c++] = local[f[i]];
            run.faceStart[++df] = c;
        }
    };

    // The first run starts at the root layer: OpenSubdiv refines it while the layers are sorted
    // and the other runs found. The tasks only use what is declared above `tasks`, until the
    // other tasks start below (the group waits for its tasks if anything throws).
    std::deque<Run> runs(1); // a deque: runs added later never move the first one
    // The positions are replayed once the three first tasks (this run's refiner, the other
    // runs' refiners, the numbering and the position array) are done.
    std::atomic<int> pending{3};
    std::function<void()> replayAll;
    tbb::task_group tasks;
    auto ready = [&] {
        if (--pending == 0) tasks.run(replayAll);
    };
    int32_t rootCount = 0;
    for (int32_t v = 0; v < V; ++v)
        if (m.layer[v] == 0) byLayer[rootCount++] = v;
    prepareRun(runs[0], 0, rootCount);
    tasks.run([&] {
        if (!runs[0].vertsPerFace.empty()) buildRefiner(runs[0], loop);
        if (--pending == 0) tasks.run(replayAll); // (not ready(): declared after tasks)
    });

    // Vertices by layer (ascending ids within a layer), and which layers copy the one below.
    std::vector<int32_t> layerStart(L + 1, 0);
    for (int32_t v = 0; v < V; ++v)
        ++layerStart[m.layer[v] + 1];
    for (int32_t k = 0; k < L; ++k)
        layerStart[k + 1] += layerStart[k];
    {
        std::vector<int32_t> fill(layerStart.begin(), layerStart.end() - 1);
        for (int32_t v = 0; v < V; ++v)
            byLayer[fill[m.layer[v]]++] = v;
    }
    std::vector<uint8_t> copiesBelow(L, 0);
    {
        std::vector<int32_t> children(V, 0);
        for (int32_t v = 0; v < V; ++v)
            if (m.parent[v] >= 0) ++children[m.parent[v]];
        std::vector<uint8_t> onlyChildren(L, 1), endsHere(L, 0);
        for (int32_t v = 0; v < V; ++v)
            if (children[v] != 1) onlyChildren[m.layer[v]] = 0;
        for (int32_t b = 0; b < B; ++b)
            endsHere[m.tip[b]] = 1;
        for (int32_t k = 1; k < L; ++k)
            copiesBelow[k] = onlyChildren[k - 1] && !endsHere[k - 1] &&
                             layerStart[k + 1] - layerStart[k] == layerStart[k] - layerStart[k - 1];
        if (!all)
            for (int32_t b = 0; b < B; ++b)
                for (int32_t k = 1; k <= m.tip[b]; ++k)
                    if (included[m.faceOffset[b] + k] != included[m.faceOffset[b] + k - 1])
                        copiesBelow[k] = 0;
    }
    std::vector<int32_t> runOf(L);
    for (int32_t k = 0; k < L; ++k) {
        if (k > 0 && !copiesBelow[k]) {
            runs.emplace_back();
            runs.back().k0 = k;
        }
        runs.back().k1 = k;
        runOf[k] = int32_t(runs.size()) - 1;
    }

    // The other runs' OpenSubdiv input, and the bundles whose new vertices get numbered.
    std::vector<int32_t> active;
    for (int32_t b = 0; b < B; ++b)
        if (splitCount[b] > 0) active.push_back(b);
    for (std::size_t ri = 1; ri < runs.size(); ++ri)
        prepareRun(runs[ri], layerStart[runs[ri].k0], layerStart[runs[ri].k0 + 1]);

    // The layers above each run's first: their local numbering (through the parents), how
    // their ids step, and finite positions (checked in layer order, before any is used).
    auto upperLayers = [&] {
        auto checkFinite = [&](int32_t v) {
            const Vec3& p = m.positions[v];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw Error(ErrorCode::InvalidArgument, "subdivide: vertex " + std::to_string(v) +
                                                            " has a non-finite position");
        };
        for (Run& run : runs) {
            const int32_t k0 = run.k0;
            for (int32_t j = layerStart[k0]; j < layerStart[k0 + 1]; ++j)
                if (local[byLayer[j]] >= 0) checkFinite(byLayer[j]);
            run.step.assign(run.k1 - k0 + 1, 0);
            run.stepUniform.assign(run.k1 - k0 + 1, 1);
            for (int32_t k = k0 + 1; k <= run.k1; ++k) {
                bool known = false;
                std::ptrdiff_t& step = run.step[k - k0];
                for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                    const int32_t v = byLayer[j];
                    const int32_t l = local[m.parent[v]];
                    local[v] = l;
                    if (l < 0) continue;
                    checkFinite(v);
                    const std::ptrdiff_t s = std::ptrdiff_t(v) - m.parent[v];
                    if (!known) step = s;
                    known = true;
                    if (s != step) run.stepUniform[k - k0] = 0;
                }
            }
        }
    };

    // OpenSubdiv refines the runs while the new vertices are numbered and the new topology is
    // assembled.
    LevelResult r;
    r.data = std::make_unique<MeshData>();
    MeshData* d = r.data.get();
    std::vector<int32_t> newStart(L + 1, V);
    int32_t newV = V;
    int64_t newCornerCount = 0, newBundleCount = 0;
    auto refineRuns = [&] {
        tbb::parallel_for(std::size_t(1), runs.size(), [&](std::size_t ri) {
            if (!runs[ri].vertsPerFace.empty()) buildRefiner(runs[ri], loop);
        });
    };
    auto numberVertices = [&] {
        for (std::size_t ri = 0; ri < runs.size(); ++ri)
            if (!runs[ri].vertsPerFace.empty())
                numberEntries(runs[ri], ri > 0 ? &runs[ri - 1] : nullptr, m, sel, active, split,
                              edgeOffset, descFace, loop);
        // Size of the result, checked before anything large is allocated.
        int64_t newFaceCount = 0;
        for (int32_t b = 0; b < B; ++b) {
            const int64_t layers = int64_t(m.tip[b]) + 1;
            if (sel[b]) {
                const int64_t children = loop ? 4 : m.arity[b];
                newBundleCount += children;
                newFaceCount += children * layers;
                newCornerCount += children * (loop ? 3 : 4) * layers;
            } else {
                newBundleCount += 1;
                newFaceCount += layers;
                newCornerCount += (int64_t(m.arity[b]) + splitCount[b]) * layers;
            }
        }
        for (int32_t k = 0; k < L; ++k) {
            const int64_t next = int64_t(newStart[k]) + int64_t(runs[runOf[k]].entryBundle.size());
            if (next > std::numeric_limits<int32_t>::max())
                throw Error(ErrorCode::InvalidArgument,
                            "subdivide: the result would have too many vertices");
            newStart[k + 1] = int32_t(next);
        }
        newV = newStart[L];
        if (newFaceCount > std::numeric_limits<int32_t>::max() ||
            newBundleCount > std::numeric_limits<int32_t>::max())
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: the result would have too many faces");
        r.vertexCount = newV;
    };
    auto vertexArrays = [&] {
        reserveLarge(d->positions, newV);
        d->positions.resize(newV);
    };
    // Old vertices keep their parents and layers; new ones follow their entries.
    auto parents = [&] {
        reserveLarge(d->parent, newV);
        d->parent.resize(newV);
        int32_t* parent = d->parent.data();
        std::copy(m.parent.begin(), m.parent.end(), parent);
        for (int32_t k = 0; k < L; ++k) {
            const Run& run = runs[runOf[k]];
            int32_t* o = parent + newStart[k];
            const int32_t n = newStart[k + 1] - newStart[k];
            if (k == 0)
                std::fill(o, o + n, -1);
            else if (k > run.k0)
                for (int32_t j = 0; j < n; ++j)
                    o[j] = newStart[k - 1] + j;
            else
                for (int32_t j = 0; j < n; ++j)
                    o[j] = newStart[k - 1] + run.parentBelow[j];
        }
    };
    auto layers = [&] {
        reserveLarge(d->layer, newV);
        d->layer.resize(newV);
        std::copy(m.layer.begin(), m.layer.end(), d->layer.begin());
        for (int32_t k = 0; k < L; ++k)
            std::fill(d->layer.begin() + newStart[k], d->layer.begin() + newStart[k + 1], k);
    };
    auto bundlesAndCorners = [&] {
        // Child c of a selected bundle has its layers contiguous. Output places are known up
        // front, so bundles fill in parallel.
        r.bundleOffsets.assign(B + 1, 0);
        std::vector<int64_t> cornerStart(B + 1, 0);
        for (int32_t b = 0; b < B; ++b) {
            const int64_t layers = int64_t(m.tip[b]) + 1;
            const int32_t children = sel[b] ? (loop ? 4 : m.arity[b]) : 1;
            r.bundleOffsets[b + 1] = r.bundleOffsets[b] + children;
            cornerStart[b + 1] =
                cornerStart[b] + (sel[b] ? int64_t(children) * (loop ? 3 : 4) * layers
                                         : (int64_t(m.arity[b]) + splitCount[b]) * layers);
        }
        d->arity.resize(newBundleCount);
        d->tip.resize(newBundleCount);
        reserveLarge(d->corners, newCornerCount);
        d->corners.resize(newCornerCount);
        tbb::parallel_for(
            tbb::blocked_range<int32_t>(0, B, 256), [&](const tbb::blocked_range<int32_t>& range) {
                std::vector<int32_t> ev;
                for (int32_t b = range.begin(); b < range.end(); ++b) {
                    const int32_t a = m.arity[b];
                    const int32_t n = m.tip[b];
                    int32_t* out = d->corners.data() + cornerStart[b];
                    if (sel[b]) {
                        const int32_t children = loop ? 4 : a;
                        const int32_t ca = loop ? 3 : 4;
                        for (int32_t c = 0; c < children; ++c) {
                            d->arity[r.bundleOffsets[b] + c] = ca;
                            d->tip[r.bundleOffsets[b] + c] = n;
                        }
                        ev.resize(a);
                        for (int32_t k = 0; k <= n; ++k) {
                            const Run& run = runs[runOf[k]];
                            const int32_t df = descFace[m.faceOffset[b] + run.k0];
                            const int32_t* ee = run.edgeEntry.data() + run.faceStart[df];
                            const int32_t* f = m.face(b, k);
                            int32_t* o = out + int64_t(k) * ca;
                            const int64_t childStride = int64_t(n + 1) * ca;
                            if (!loop) {
                                const int32_t base = newStart[k];
                                const int32_t fp = base + run.faceEntry[df];
                                int32_t prev = base + ee[a - 1];
                                for (int32_t c = 0; c < a; ++c, o += childStride) {
                                    const int32_t next = base + ee[c];
                                    o[0] = f[c];
                                    o[1] = next;
                                    o[2] = fp;
                                    o[3] = prev;
                                    prev = next;
                                }
                                continue;
                            }
                            for (int32_t i = 0; i < a; ++i)
                                ev[i] = newStart[k] + ee[i];
                            // Loop: (c0,E01,E20), (c1,E12,E01), (c2,E20,E12), (E01,E12,E20).
                            const int32_t tri[4][3] = {{f[0], ev[0], ev[2]},
                                                       {f[1], ev[1], ev[0]},
                                                       {f[2], ev[2], ev[1]},
                                                       {ev[0], ev[1], ev[2]}};
                            for (int32_t c = 0; c < children; ++c, o += childStride)
                                std::copy(tri[c], tri[c] + 3, o);
                        }
                    } else {
                        d->arity[r.bundleOffsets[b]] = a + splitCount[b];
                        d->tip[r.bundleOffsets[b]] = n;
                        for (int32_t k = 0; k <= n; ++k) {
                            const int32_t* f = m.face(b, k);
                            if (splitCount[b] == 0) {
                                out = std::copy(f, f + a, out);
                                continue;
                            }
                            const Run& run = runs[runOf[k]];
                            const int32_t df = descFace[m.faceOffset[b] + run.k0];
                            const int32_t* ee = run.edgeEntry.data() + run.faceStart[df];
                            for (int32_t i = 0; i < a; ++i) {
                                *out++ = f[i];
                                if (split[edgeOffset[b] + i]) *out++ = newStart[k] + ee[i];
                            }
                        }
                    }
                }
            });
        d->rebuildOffsets();
        r.faceMap.resize(F);
        for (int32_t b = 0; b < B; ++b) {
            const int32_t first = d->faceOffset[r.bundleOffsets[b]];
            for (int32_t k = 0; k <= m.tip[b]; ++k)
                r.faceMap[m.faceOffset[b] + k] = first + k;
        }
    };
    // Positions: per run, its layers in blocks of up to kBlockLayers, each block replaying the
    // run's stencils (in parallel over stencils: first those that read no children, then the
    // rest). Every write has a fixed place and the arithmetic does not depend on the blocks,
    // so the result is the same for any thread count.
    struct Block {
        int32_t run, c0, c1; // layers c0..c1
    };
    std::vector<Block> blocks;
    for (int32_t ri = 0; ri < int32_t(runs.size()); ++ri) {
        const Run& run = runs[ri];
        const int32_t n = run.k1 - run.k0 + 1;
        const int32_t g = run.vertsPerFace.empty() ? 1 : (n + kBlockLayers - 1) / kBlockLayers;
        for (int32_t q = 0; q < g; ++q)
            blocks.push_back({ri, run.k0 + n * q / g, run.k0 + n * (q + 1) / g - 1});
    }
    auto positions = [&](const Block& block) {
        const Run& run = runs[block.run];
        const int32_t c0 = block.c0, c1 = block.c1, n = c1 - c0 + 1;
        // In place when ids step uniformly from the block's second layer on.
        bool uniform = true;
        for (int32_t k = c0 + 2; k <= c1; ++k)
            uniform = uniform && run.stepUniform[k - run.k0] &&
                      run.step[k - run.k0] == run.step[c0 + 2 - run.k0];
        std::vector<int32_t> ids0, ids1; // local index -> id on layers c0, c0 + 1
        std::vector<Vec3> srcGathered, oldGathered;
        const bool refined = !run.vertsPerFace.empty();
        if (refined) {
            const std::size_t locals = run.localVertex.size();
            std::vector<Vec3> scratch(std::size_t(run.scratchCount) * n);
            BlockPlaces g;
            g.n = n;
            if (uniform) {
                auto idsOn = [&](int32_t k, std::vector<int32_t>& ids) {
                    ids.resize(locals);
                    for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                        const int32_t v = byLayer[j];
                        if (local[v] >= 0) ids[local[v]] = v;
                    }
                };
                if (c0 > run.k0) idsOn(c0, ids0);
                g.ids0 = c0 > run.k0 ? ids0.data() : run.localVertex.data();
                if (n > 1) idsOn(c0 + 1, ids1);
                g.ids1 = n > 1 ? ids1.data() : g.ids0;
                g.stride = n > 2 ? run.step[c0 + 2 - run.k0] : 1;
                g.source = m.positions.data();
                g.old = d->positions.data();
            } else {
                srcGathered.resize(locals * n);
                oldGathered.resize(locals * n);
                for (int32_t k = c0; k <= c1; ++k)
                    for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                        const int32_t v = byLayer[j];
                        if (local[v] >= 0)
                            srcGathered[std::size_t(local[v]) * n + (k - c0)] = m.positions[v];
                    }
                g.source = srcGathered.data();
                g.old = oldGathered.data();
            }
            g.slots = run.slots.data();
            g.fresh = d->positions.data() + newStart[c0];
            g.freshStride = std::ptrdiff_t(run.entryBundle.size());
            g.scratch = scratch.data();
            const Stencils& st = run.stencils;
            const int32_t S = int32_t(st.child.size());
            if (run.refiner) { // a single layer, in place
                LayerTargets targets{&g};
                Far::PrimvarRefinerReal<double>(*run.refiner)
                    .Interpolate(1, LayerSources{&g}, targets);
            } else if (st.split == 0) {
                replay(st, g, 0, S);
            } else {
                const int32_t grain = 4096;
                tbb::parallel_for(tbb::blocked_range<int32_t>(0, st.split, grain),
                                  [&](const tbb::blocked_range<int32_t>& q) {
                                      replay(st, g, q.begin(), q.end());
                                  });
                tbb::parallel_for(tbb::blocked_range<int32_t>(st.split, S, grain),
                                  [&](const tbb::blocked_range<int32_t>& q) {
                                      replay(st, g, q.begin(), q.end());
                                  });
            }
        }
        for (int32_t k = c0; k <= c1; ++k) {
            // Old vertices outside the refinement, or outside the selection, stay put.
            for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                if (!refined || local[v] < 0 || (!all && !touched[v]))
                    d->positions[v] = m.positions[v];
                else if (!uniform)
                    d->positions[v] = oldGathered[std::size_t(local[v]) * n + (k - c0)];
            }
            if (all) continue;
            // Split edges no selected face uses get their midpoints.
            for (std::size_t j = 0; j < run.entryBundle.size(); ++j) {
                if (run.entryEdge[j] < 0 || run.entrySmooth[j]) continue;
                const int32_t b = run.entryBundle[j], i = run.entryEdge[j], a = m.arity[b];
                const int32_t* f = m.face(b, k);
                d->positions[newStart[k] + j] =
                    0.5 * (m.positions[f[i]] + m.positions[f[(i + 1) % a]]);
            }
        }
    };
    replayAll = [&] {
        tbb::parallel_for(std::size_t(0), runs.size(), [&](std::size_t ri) {
            Run& run = runs[ri];
            if (!run.refiner) return;
            assignSlots(run, m, descFace);
            if (run.k1 == run.k0) return; // interpolated directly
            recordStencils(run);
            run.refiner.reset(); // the stencils and slots are all the replay needs
        });
        tbb::parallel_for(std::size_t(0), blocks.size(),
                          [&](std::size_t q) { positions(blocks[q]); });
        // Release the large temporaries here, in parallel, rather than at the end.
        tbb::parallel_for(std::size_t(0), runs.size(), [&](std::size_t ri) {
            runs[ri].refiner.reset();
            runs[ri].stencils = Stencils();
            std::vector<ChildSlot>().swap(runs[ri].slots);
        });
    };

    // The tasks: OpenSubdiv refines and records while the new vertices are numbered; then the
    // topology is assembled, and the positions replayed as soon as both the stencils and the
    // position array are there.
    tasks.run([&] {
        refineRuns();
        ready();
    });
    tasks.run([&] {
        upperLayers();
        numberVertices();
        tasks.run(parents);
        tasks.run(layers);
        tasks.run([&] {
            bundlesAndCorners();
            if (alongside) alongside(r);
        });
        vertexArrays();
        ready();
    });
    tasks.wait();
    return r;
}

// The maps of topology.hpp for the composed levels: vertex ids survive, new vertices come from
// several old ones (origin -1); a child face comes from its parent face, the first child is the
// one the parent maps to. Each array is written once, in one pass.
void buildMaps(EditResult& result, const MeshData& m0, const LevelResult& r,
               const std::vector<int32_t>& bundleOffsets)
{
    const MeshData& d = *r.data;
    const int32_t B = int32_t(m0.arity.size());
    const int32_t V0 = int32_t(m0.positions.size());
    const int32_t V1 = r.vertexCount;
    const int32_t F0 = m0.faceOffset[B];
    const int32_t F1 = d.faceOffset.back();
    // Sized first (zero-filled, which also faults the pages in), then written through pointers.
    auto sized = [](std::vector<int32_t>& v, int64_t n) {
        reserveLarge(v, std::size_t(n));
        v.resize(std::size_t(n));
        return v.data();
    };
    tbb::parallel_invoke(
        [&] {
            int32_t* o = sized(result.vertexMap, V0);
            for (int32_t v = 0; v < V0; ++v)
                o[v] = v;
        },
        [&] {
            int32_t* o = sized(result.vertexOrigin, V1);
            for (int32_t v = 0; v < V0; ++v)
                o[v] = v;
            std::fill(o + V0, o + V1, -1);
        },
        [&] {
            int32_t* o = sized(result.newVertices, V1 - V0);
            for (int32_t v = V0; v < V1; ++v)
                o[v - V0] = v;
        },
        [&] {
            int32_t* o = sized(result.faceOrigin, F1);
            for (int32_t b = 0; b < B; ++b)
                for (int32_t c = bundleOffsets[b]; c < bundleOffsets[b + 1]; ++c)
                    for (int32_t k = 0; k <= m0.tip[b]; ++k)
                        *o++ = m0.faceOffset[b] + k;
        },
        [&] {
            // Every child but the first of a bundle is new (faceMap sends to the first).
            int32_t* o = sized(result.newFaces, F1 - F0);
            for (int32_t b = 0; b < B; ++b)
                for (int32_t f = d.faceOffset[bundleOffsets[b] + 1];
                     f < d.faceOffset[bundleOffsets[b + 1]]; ++f)
                    *o++ = f;
        });
}

} // namespace

EditResult subdivide(HairMesh& mesh, SubdivScheme scheme, Span<const int32_t> bundles,
                     int32_t levels, SubdivBundleMap* bundleMap)
{
    const MeshData& m0 = internal::meshData(mesh);
    const int32_t B = int32_t(m0.arity.size());
    if (scheme != SubdivScheme::CatmullClark && scheme != SubdivScheme::Loop)
        throw Error(ErrorCode::InvalidArgument,
                    "subdivide: unknown scheme " + std::to_string(int(scheme)));
    if (levels < 1 || levels > 6)
        throw Error(ErrorCode::InvalidArgument,
                    "subdivide: levels must be between 1 and 6, not " + std::to_string(levels));
    if (bundles.empty()) throw Error(ErrorCode::InvalidArgument, "subdivide: no bundles selected");
    std::vector<uint8_t> sel(B, 0);
    for (int32_t b : bundles) {
        if (b < 0 || b >= B)
            throw Error(ErrorCode::InvalidArgument, "subdivide: bundle " + std::to_string(b) +
                                                        " does not exist (the mesh has " +
                                                        std::to_string(B) + " bundles)");
        if (sel[b])
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: bundle " + std::to_string(b) + " is selected twice");
        sel[b] = 1;
    }

    // Compose the levels on private copies; the mesh is replaced only at the end. The maps are
    // composed (and, after the last level, the EditResult built) while OpenSubdiv refines.
    const int32_t F0 = m0.faceOffset[B];
    std::vector<int32_t> faceMap(F0);
    for (int32_t f = 0; f < F0; ++f)
        faceMap[f] = f;
    std::vector<int32_t> bundleOffsets(B + 1);
    for (int32_t b = 0; b <= B; ++b)
        bundleOffsets[b] = b;
    EditResult result;
    std::unique_ptr<MeshData> current;
    for (int32_t level = 0; level < levels; ++level) {
        const MeshData& m = current ? *current : m0;
        std::vector<uint8_t> next;
        auto alongside = [&](const LevelResult& r) {
            for (int32_t& f : faceMap)
                f = r.faceMap[f];
            for (int32_t& o : bundleOffsets)
                o = r.bundleOffsets[o];
            // The children of selected bundles are the next level's selection.
            next.assign(r.data->arity.size(), 0);
            for (int32_t b = 0; b < int32_t(m.arity.size()); ++b)
                if (sel[b])
                    for (int32_t c = r.bundleOffsets[b]; c < r.bundleOffsets[b + 1]; ++c)
                        next[c] = 1;
            if (level + 1 == levels) buildMaps(result, m0, r, bundleOffsets);
        };
        LevelResult r;
        try {
            r = refineOnce(m, sel, scheme, alongside);
        } catch (const std::bad_alloc&) {
            throw Error(ErrorCode::OutOfMemory, "subdivide: out of memory for level " +
                                                    std::to_string(level + 1) + " of " +
                                                    std::to_string(levels));
        }
        sel.swap(next);
        current = std::move(r.data);
    }

    // Each new bundle keeps the group of the bundle it was refined from.
    std::vector<int32_t> oldBundleOf(current->arity.size(), -1);
    for (int32_t b = 0; b < B; ++b)
        for (int32_t c = bundleOffsets[b]; c < bundleOffsets[b + 1]; ++c)
            oldBundleOf[c] = b;
    internal::carryGroups(*current, m0, nullptr, &oldBundleOf);
    result.faceMap.swap(faceMap);
    current->topologyRevision = internal::newTopologyRevision();
    result.topologyRevision = current->topologyRevision;
    if (bundleMap) bundleMap->offsets.swap(bundleOffsets);
    internal::meshData(mesh) = std::move(*current); // no throw from here on
    return result;
}

EditResult subdivideAll(HairMesh& mesh, SubdivScheme scheme, int32_t levels,
                        SubdivBundleMap* bundleMap)
{
    const int32_t B = int32_t(mesh.bundleCount());
    std::vector<int32_t> all(B);
    for (int32_t b = 0; b < B; ++b)
        all[b] = b;
    return subdivide(mesh, scheme, Span<const int32_t>(all.data(), all.size()), levels, bundleMap);
}

SubdivScheme parseSubdivScheme(const std::string& name)
{
    if (name == "catmull-clark" || name == "catmullclark" || name == "cc")
        return SubdivScheme::CatmullClark;
    if (name == "loop") return SubdivScheme::Loop;
    throw Error(ErrorCode::InvalidArgument,
                "unknown subdivision scheme '" + name + "' (catmull-clark or loop)");
}

} // namespace hairmesh
