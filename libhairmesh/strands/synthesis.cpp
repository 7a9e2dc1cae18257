// SPDX-License-Identifier: Apache-2.0
// Strand synthesis from the embedding: layer points, then a C1 Catmull-Rom through them.
#include "strands/strands_internal.hpp"
#include "util/memory.hpp"
#include "util/simd.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace hairmesh {
namespace internal {

void parallelChunks(std::size_t n, std::size_t grain, const ProgressFn& progress, double from,
                    double to, const std::function<void(std::size_t, std::size_t)>& body)
{
    // Waves let the calling thread report progress and cancel between them.
    const std::size_t waves =
        progress ? std::max<std::size_t>(1, std::min<std::size_t>(32, n / (grain * 4) + 1)) : 1;
    const std::size_t perWave = (n + waves - 1) / waves;
    for (std::size_t w = 0; w < waves; ++w) {
        std::size_t b = w * perWave, e = std::min(n, b + perWave);
        if (b < e) {
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(b, e, grain),
                [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
        }
        if (progress && !progress(from + (to - from) * double(w + 1) / double(waves)))
            throw Error(ErrorCode::Cancelled, "cancelled");
    }
}

namespace {

// Strands of one bundle are synthesised kLanes at a time, one lane each: the layer points,
// knots and tangents of a lane group are structure-of-arrays rows of kLanes doubles (row k,
// lane l at k * kLanes + l), so every step is a loop over the lanes that the compiler turns
// into vector instructions (2 doubles a register at the SSE2 baseline, 4 on AVX2, 8 on
// AVX-512; synthesizeChunk dispatches). Each lane runs the IEEE operations of the scalar
// construction (CatmullRom::build, then the Hermite basis) in the same order, without FMA
// (-ffp-contract=off), so every path gives the bits of the scalar code. Strands of a group
// share the bundle (its arity, tip, face vertices, broadcast to every lane): grow() stores
// strands sorted by bundle, so groups are full but at the ends of bundles.
constexpr int kLanes = 8;

#if defined(__GNUC__)
#define HAIRMESH_SYNTH_KERNEL inline __attribute__((always_inline))
#else
#define HAIRMESH_SYNTH_KERNEL inline
#endif

// pointsPerStrand mode: the points' segments and bases depend only on the span count.
struct FixedTable {
    std::vector<int32_t> segment;
    std::vector<float> basis;
    std::vector<int32_t> exact;  // layer index when the point is a layer point, else -1
};

// What every strand of a call shares: the Hermite basis of the samples of a span
// (samplesPerSegment mode) or one FixedTable per span count (pointsPerStrand mode). Kept per
// calling thread between calls (the basis rebuilt when the options change, a table added for a
// span count not seen before), so re-synthesis frame after frame allocates nothing.
struct Tables {
    int32_t sps = -1;
    int64_t count = -1;
    std::vector<float> spanBasis;
    std::vector<FixedTable> fixed;
};

// The cubic Hermite basis h00, h10, h01, h11 at u, in float.
void hermiteBasis(float* h4, double u)
{
    const double u2 = u * u, u3 = u2 * u;
    h4[0] = float(2 * u3 - 3 * u2 + 1);
    h4[1] = float(u3 - 2 * u2 + u);
    h4[2] = float(-2 * u3 + 3 * u2);
    h4[3] = float(u3 - u2);
}

const Tables& tablesFor(const MeshData& m, int32_t sps, int64_t count)
{
    static thread_local Tables tab;
    if (tab.sps != sps || tab.count != count) {
        tab.sps = sps;
        tab.count = count;
        tab.spanBasis.resize(4 * std::size_t(sps));
        for (int32_t j = 0; j < sps; ++j)
            hermiteBasis(tab.spanBasis.data() + 4 * j, double(j) / sps);
        tab.fixed.clear();
    }
    if (count <= 0) return tab;
    // A table for each span count the mesh uses (built once, kept while count stays).
    for (int32_t n : m.tip) {
        if (n < 1) continue;
        if (tab.fixed.size() <= std::size_t(n)) tab.fixed.resize(std::size_t(n) + 1);
        FixedTable& f = tab.fixed[std::size_t(n)];
        if (!f.segment.empty()) continue;
        f.segment.resize(std::size_t(count));
        f.basis.resize(4 * std::size_t(count));
        f.exact.assign(std::size_t(count), -1);
        for (int64_t q = 0; q < count; ++q) {
            // Exact rational position q * n / (count - 1), split into segment and fraction.
            int64_t num = q * n, den = count - 1;
            int32_t seg = int32_t(std::min<int64_t>(n - 1, num / den));
            double u = double(num - int64_t(seg) * den) / double(den);
            if (num % den == 0) f.exact[std::size_t(q)] = int32_t(num / den);
            f.segment[std::size_t(q)] = seg;
            hermiteBasis(f.basis.data() + 4 * q, u);
        }
    }
    return tab;
}

// A row of the lane group: one double (or float) per lane, as GCC / clang vector types, which
// each instruction set lowers to its own registers (4 SSE2, 2 AVX2 or 1 AVX-512 register of
// doubles); +, -, *, / on them are the lane-wise IEEE operations.
typedef double VD __attribute__((vector_size(8 * kLanes)));
typedef float VF __attribute__((vector_size(4 * kLanes)));
typedef long long VL __attribute__((vector_size(8 * kLanes)));

HAIRMESH_SYNTH_KERNEL VD splat(double x)
{
    VD v;
    for (int l = 0; l < kLanes; ++l) v[l] = x;
    return v;
}
HAIRMESH_SYNTH_KERNEL VF splatf(float x)
{
    VF v;
    for (int l = 0; l < kLanes; ++l) v[l] = x;
    return v;
}
HAIRMESH_SYNTH_KERNEL VF toFloat(VD v) { return __builtin_convertvector(v, VF); }

// Correctly rounded square roots lane by lane (without errno the compiler makes the
// instruction set's vector square root of them).
struct IsaSse2 {};
struct IsaAvx2 {};
struct IsaAvx512 {};
template <class Isa> HAIRMESH_SYNTH_KERNEL VD sqrtLanes(Isa, VD v)
{
    for (int l = 0; l < kLanes; ++l) v[l] = std::sqrt(v[l]);
    return v;
}
// k > eps ? k : eps lane by lane (NaN gives eps, as the scalar select).
HAIRMESH_SYNTH_KERNEL VD atLeast(VD k, double eps)
{
    const VD e = splat(eps);
    const VL m = (VL)(k > e);  // GCC and clang name the mask's element type differently
    return (VD)(((VL)k & m) | ((VL)e & ~m));
}

// Per-thread rows of one lane group; they grow to the largest bundle seen and stay.
struct Lanes {
    Buffer<VD> store;  // 64-byte aligned
    std::vector<float> dummy;  // where the unused lanes of a group write
    VD *w = nullptr, *px = nullptr, *py = nullptr, *pz = nullptr, *t = nullptr, *mx = nullptr,
       *my = nullptr, *mz = nullptr;
    void reserve(int32_t arity, int32_t tip, int64_t count)
    {
        const std::size_t rows = std::size_t(tip) + 1, need = std::size_t(arity) + 7 * rows;
        if (store.size() < need) store.resize(need);
        if (dummy.size() < 3 * std::size_t(count)) dummy.resize(3 * std::size_t(count));
        VD* p = store.data();
        w = p;
        p += arity;
        VD** rowsOf[7] = {&px, &py, &pz, &t, &mx, &my, &mz};
        for (VD** r : rowsOf) {
            *r = p;
            p += rows;
        }
    }
};

// Everything a chunk reads.
struct SynthRun {
    const MeshData* m;
    const Strands* st;
    const Tables* tab;
    float* points;
    float* widths;
    double alpha;
    int32_t sps;
    bool fixedCount;
    float w0, w1;
};

// Layer points of the group: row k holds sum_c w_c V_c^k for each lane.
HAIRMESH_SYNTH_KERNEL void groupLayerPoints(Lanes& s, const MeshData& m, int32_t b)
{
    const int32_t a = m.arity[b], n = m.tip[b];
    for (int32_t k = 0; k <= n; ++k) {
        const int32_t* f = m.face(b, k);
        VD x = splat(0.0), y = x, z = x;
        for (int32_t c = 0; c < a; ++c) {
            const Vec3 v = m.positions[f[c]];
            const VD w = s.w[c];
            x = x + w * splat(v.x);
            y = y + w * splat(v.y);
            z = z + w * splat(v.z);
        }
        s.px[k] = x;
        s.py[k] = y;
        s.pz[k] = z;
    }
}

// Knots (|dP|^alpha, at least 1e-12) and Barry-Goldman tangents d/dt of rows 0..n, n >= 1.
template <class Isa> HAIRMESH_SYNTH_KERNEL void groupSpline(Lanes& s, int32_t n, double alpha)
{
    const VD* px = s.px;
    const VD* py = s.py;
    const VD* pz = s.pz;
    VD* t = s.t;
    t[0] = splat(0.0);
    for (int32_t i = 1; i <= n; ++i) {
        const VD dx = px[i] - px[i - 1], dy = py[i] - py[i - 1], dz = pz[i] - pz[i - 1];
        const VD len2 = dx * dx + dy * dy + dz * dz;
        const VD k = alpha == 0.0   ? splat(1.0)
                     : alpha == 0.5 ? sqrtLanes(Isa{}, sqrtLanes(Isa{}, len2))
                                    : sqrtLanes(Isa{}, len2);
        t[i] = t[i - 1] + atLeast(k, 1e-12);
    }
    VD* const m3[3] = {s.mx, s.my, s.mz};
    const VD* const p3[3] = {px, py, pz};
    for (int d = 0; d < 3; ++d) {
        VD* mm = m3[d];
        const VD* P = p3[d];
        mm[0] = (P[1] - P[0]) / (t[1] - t[0]);
        mm[n] = (P[n] - P[n - 1]) / (t[n] - t[n - 1]);
        for (int32_t i = 1; i < n; ++i) {
            const VD t0 = t[i - 1], t1 = t[i], t2 = t[i + 1];
            mm[i] = (P[i] - P[i - 1]) / (t1 - t0) - (P[i + 1] - P[i - 1]) / (t2 - t0) +
                    (P[i + 1] - P[i]) / (t2 - t1);
        }
    }
}

// One value of every lane to its strand's point array.
HAIRMESH_SYNTH_KERNEL void scatter(float* const* out, std::size_t at, VF v)
{
    for (int l = 0; l < kLanes; ++l) out[l][at] = v[l];
}

// samplesPerSegment mode: sps points per span from the span basis (in float), then the layer
// points exactly (basis rounding must not move them).
HAIRMESH_SYNTH_KERNEL void groupSampled(const Lanes& s, float* const* out, int32_t n, int32_t sps,
                                        const float* basis)
{
    const VD* const p3[3] = {s.px, s.py, s.pz};
    const VD* const m3[3] = {s.mx, s.my, s.mz};
    for (int32_t seg = 0; seg < n; ++seg) {
        const VD h = s.t[seg + 1] - s.t[seg];
        for (int d = 0; d < 3; ++d) {
            const VF c0 = toFloat(p3[d][seg]), c1 = toFloat(m3[d][seg] * h),
                     c2 = toFloat(p3[d][seg + 1]), c3 = toFloat(m3[d][seg + 1] * h);
            for (int32_t j = 0; j < sps; ++j) {
                const float* h4 = basis + 4 * j;
                const VF v = splatf(h4[0]) * c0 + splatf(h4[1]) * c1 + splatf(h4[2]) * c2 +
                             splatf(h4[3]) * c3;
                scatter(out, 3 * (std::size_t(seg) * sps + j) + d, v);
            }
        }
    }
    for (int32_t k = 0; k <= n; ++k)
        for (int d = 0; d < 3; ++d) scatter(out, 3 * std::size_t(k) * sps + d, toFloat(p3[d][k]));
}

// pointsPerStrand mode: each point from its precomputed segment and basis (in double, as the
// scalar code), layer points exactly.
HAIRMESH_SYNTH_KERNEL void groupFixed(const Lanes& s, float* const* out, const FixedTable& tab,
                                      int64_t count)
{
    const VD* const p3[3] = {s.px, s.py, s.pz};
    const VD* const m3[3] = {s.mx, s.my, s.mz};
    for (int64_t q = 0; q < count; ++q) {
        const int32_t ex = tab.exact[std::size_t(q)];
        if (ex >= 0) {
            for (int d = 0; d < 3; ++d) scatter(out, 3 * std::size_t(q) + d, toFloat(p3[d][ex]));
            continue;
        }
        const int32_t seg = tab.segment[std::size_t(q)];
        const float* h4 = tab.basis.data() + 4 * q;
        const VD b0 = splat(h4[0]), b1 = splat(h4[1]), b2 = splat(h4[2]), b3 = splat(h4[3]);
        const VD h = s.t[seg + 1] - s.t[seg];
        for (int d = 0; d < 3; ++d) {
            const VD v = b0 * p3[d][seg] + b1 * (m3[d][seg] * h) + b2 * p3[d][seg + 1] +
                         b3 * (m3[d][seg + 1] * h);
            scatter(out, 3 * std::size_t(q) + d, toFloat(v));
        }
    }
}

// Widths from root to tip, linear in the point index.
HAIRMESH_SYNTH_KERNEL void writeWidths(float* __restrict wid, int64_t count, float w0, float w1)
{
    // An int32 index (a strand has fewer than 2^31 points): the same floats, and it vectorises.
    const float inv = count > 1 ? 1.0f / float(count - 1) : 0.0f;
    const int32_t n = int32_t(count);
    for (int32_t q = 0; q < n; ++q) {
        float f = float(q) * inv;
        wid[q] = w0 + (w1 - w0) * f;
    }
}

// Strands [i0, i0 + lanes) of one bundle: weights into the lane rows (the unused lanes repeat
// the last strand and write to scratch), layer points, spline, points, then widths.
template <class Isa>
HAIRMESH_SYNTH_KERNEL void synthesizeGroup(const SynthRun& run, Lanes& s, std::size_t i0,
                                           int lanes)
{
    const MeshData& m = *run.m;
    const Strands& st = *run.st;
    const int32_t b = st.bundleIds[i0];
    const int32_t a = m.arity[b], n = m.tip[b];
    const int64_t count = st.offsets[i0 + 1] - st.offsets[i0];
    s.reserve(a, n, count);
    float* out[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const std::size_t i = i0 + std::size_t(std::min(l, lanes - 1));
        const double* w = st.weights.data() + st.weightOffsets[i];
        for (int32_t c = 0; c < a; ++c) s.w[c][l] = w[c];
        out[l] = l < lanes ? run.points + 3 * st.offsets[i] : s.dummy.data();
    }
    groupLayerPoints(s, m, b);
    if (n == 0) {  // a bundle without layers: every point is the root
        for (int64_t q = 0; q < count; ++q) {
            scatter(out, 3 * std::size_t(q), toFloat(s.px[0]));
            scatter(out, 3 * std::size_t(q) + 1, toFloat(s.py[0]));
            scatter(out, 3 * std::size_t(q) + 2, toFloat(s.pz[0]));
        }
    } else {
        groupSpline<Isa>(s, n, run.alpha);
        if (!run.fixedCount)
            groupSampled(s, out, n, run.sps, run.tab->spanBasis.data());
        else
            groupFixed(s, out, run.tab->fixed[std::size_t(n)], count);
    }
    for (int l = 0; l < lanes; ++l) {
        float* wid = run.widths + st.offsets[i0 + std::size_t(l)];
        if (n == 0)
            std::fill(wid, wid + count, run.w0);
        else
            writeWidths(wid, count, run.w0, run.w1);
    }
}

// Strands [begin, end): runs of one bundle, kLanes strands a group.
template <class Isa>
HAIRMESH_SYNTH_KERNEL void synthesizeChunkBody(const SynthRun& run, std::size_t begin,
                                               std::size_t end)
{
    static thread_local Lanes lanes;
    const Buffer<int32_t>& bundle = run.st->bundleIds;
    for (std::size_t i = begin; i < end;) {
        std::size_t j = i + 1;
        while (j < end && j - i < std::size_t(kLanes) && bundle[j] == bundle[i]) ++j;
        synthesizeGroup<Isa>(run, lanes, i, int(j - i));
        i = j;
    }
}

using ChunkFn = void (*)(const SynthRun&, std::size_t, std::size_t);

void synthesizeChunkBaseline(const SynthRun& run, std::size_t b, std::size_t e)
{
    synthesizeChunkBody<IsaSse2>(run, b, e);
}

#if HAIRMESH_SIMD_DISPATCH
// The same code for wider vectors (util/simd.hpp); no FMA, so the bits stay the baseline's.
HAIRMESH_TARGET_AVX2 __attribute__((flatten)) void synthesizeChunkAvx2(const SynthRun& run,
                                                                       std::size_t b,
                                                                       std::size_t e)
{
    synthesizeChunkBody<IsaAvx2>(run, b, e);
}
HAIRMESH_TARGET_AVX512 __attribute__((flatten)) void
synthesizeChunkAvx512(const SynthRun& run, std::size_t b, std::size_t e)
{
    synthesizeChunkBody<IsaAvx512>(run, b, e);
}
#endif

ChunkFn pickChunkFn()
{
#if HAIRMESH_SIMD_DISPATCH
    return simdSelect<ChunkFn>(synthesizeChunkBaseline, synthesizeChunkAvx2,
                               synthesizeChunkAvx512);
#else
    return synthesizeChunkBaseline;
#endif
}

// The last step that may throw (memory, or caller-owned arrays that are too small): the
// arrays keep their memory when it is large enough (re-synthesis frame after frame); fresh
// memory gets huge-page advice before the writing threads first touch it.
void reserveOutputs(Strands& st, std::size_t N, std::size_t P)
{
    const bool freshPoints = st.points.capacity() < 3 * P, freshWidths = st.widths.capacity() < P,
               freshOffsets = st.offsets.capacity() < N + 1;
    st.points.reserve(3 * P);
    st.widths.reserve(P);
    st.offsets.reserve(N + 1);
    if (freshPoints || freshWidths || freshOffsets)
        adviseHugePages({freshPoints ? extentOf(st.points) : Extent{nullptr, 0},
                         freshWidths ? extentOf(st.widths) : Extent{nullptr, 0},
                         freshOffsets ? extentOf(st.offsets) : Extent{nullptr, 0}});
}

} // namespace

void requireValid(const Strands& s, const char* what)
{
    if (!s.valid())
        throwError(ErrorCode::InvalidOperation, what,
                   ": the strands are invalid (an in-place re-synthesis was cancelled or failed "
                   "part way): resynthesize them first");
}

// Point counts and the tables first, then the outputs (all allocation before any write, so a
// failure leaves st as it was), then offsets and, in parallel, each lane group of strands:
// layer points, spline, points, widths.
void synthesize(Strands& st, const MeshData& m, const ProgressFn& progress)
{
    const std::size_t N = st.bundleIds.size();
    const SynthesisOptions& opt = st.synthesis;
    const bool fixedCount = opt.pointsPerStrand > 0;
    const int32_t sps = std::max(1, opt.samplesPerSegment);
    // A strand's point count depends only on its bundle's tip.
    std::size_t P = 0;
    for (std::size_t i = 0; i < N; ++i)
        P += fixedCount ? std::size_t(opt.pointsPerStrand)
                        : std::size_t(m.tip[st.bundleIds[i]]) * std::size_t(sps) + 1;
    const Tables& tab = tablesFor(m, sps, fixedCount ? opt.pointsPerStrand : 0);
    reserveOutputs(st, N, P);

    StrandsState::setValid(st, false);  // until every value is written
    st.offsets.resize(N + 1);
    st.points.resize(3 * P);
    st.widths.resize(P);
    int64_t* off = st.offsets.data();
    off[0] = 0;
    for (std::size_t i = 0; i < N; ++i)
        off[i + 1] = off[i] + (fixedCount ? opt.pointsPerStrand
                                          : int64_t(m.tip[st.bundleIds[i]]) * sps + 1);

    const SynthRun run{&m,  &st,        &tab,          st.points.data(), st.widths.data(),
                       splineAlpha(opt.spline), sps, fixedCount, opt.rootWidth, opt.tipWidth};
    const ChunkFn chunk = pickChunkFn();
    auto body = [&](std::size_t begin, std::size_t end) { chunk(run, begin, end); };
    parallelChunks(N, 1024, progress, 0.0, 1.0, std::ref(body));  // a reference: no allocation
    StrandsState::setValid(st, true);
}

} // namespace internal

static void checkSynthesis(const SynthesisOptions& o)
{
    if (o.samplesPerSegment < 1 || o.samplesPerSegment > 1024)
        internal::throwError(ErrorCode::InvalidArgument,
                             "samples per segment must be in [1, 1024], not ", o.samplesPerSegment);
    if (o.pointsPerStrand < 0 || o.pointsPerStrand == 1 || o.pointsPerStrand > 65536)
        internal::throwError(
            ErrorCode::InvalidArgument,
            "points per strand must be 0 (use samples per segment) or in [2, 65536], not ",
            o.pointsPerStrand);
    if (!std::isfinite(o.rootWidth) || !std::isfinite(o.tipWidth) || o.rootWidth < 0 ||
        o.tipWidth < 0)
        throw Error(ErrorCode::InvalidArgument, "strand widths must be finite and non-negative");
    int s = int(o.spline);
    if (s < 0 || s > 2)
        internal::throwError(ErrorCode::InvalidArgument, "unknown spline type ", s);
}

// Cancellable re-synthesis fills new arrays and then takes them; a wrapped array (caller-owned
// memory) gets the values copied in instead (Buffer's move), so it stays the caller's.
template <typename T> static void fitsWrapped(const Buffer<T>& to, const Buffer<T>& from)
{
    if (!to.ownsMemory() && from.size() > to.capacity())
        internal::throwError(ErrorCode::InvalidArgument, "resynthesize: ", from.size(),
                             " values do not fit the capacity of ", to.capacity(),
                             " of the caller's memory a strands array wraps");
}

// Every check before anything is written: a refused call leaves the strands as they were.
static void checkResynthesis(const Strands& strands, const HairMesh& mesh)
{
    const internal::MeshData& m = internal::meshData(mesh);
    if (!strands.hasEmbedding())
        throw Error(ErrorCode::InvalidArgument,
                    "resynthesize: these strands have no embedding (read from a file?)");
    if (strands.topologyHash != mesh.topologyHash())
        throw Error(
            ErrorCode::InvalidArgument,
            "resynthesize: the mesh's topology differs from the one the strands were grown on");
    checkSynthesis(strands.synthesis);
    for (const Vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument,
                        "resynthesize: the mesh has non-finite vertex positions");
}

void resynthesize(Strands& strands, const HairMesh& mesh, const ResynthesisOptions& options)
{
    const internal::MeshData& m = internal::meshData(mesh);
    checkResynthesis(strands, mesh);
    const ProgressFn& progress = options.progress;
    if (!progress || options.commit == Commit::InPlace) {
        // In the strands' own arrays: their memory stays put frame after frame. Without a
        // progress callback nothing can interrupt it (every check is done and it allocates
        // before it writes), so this is transactional too; with one (Commit::InPlace) a
        // cancel leaves the strands marked invalid (synthesize marks them while it writes).
        internal::synthesize(strands, m, progress);
        strands.tagChanged();
        return;
    }
    // With one, into new arrays taken at the end, so a cancel leaves the strands as they were.
    Strands next;
    next.bundleIds.swap(strands.bundleIds);
    next.weightOffsets.swap(strands.weightOffsets);
    next.weights.swap(strands.weights);
    next.synthesis = strands.synthesis;
    auto giveBack = [&] {
        strands.bundleIds.swap(next.bundleIds);
        strands.weightOffsets.swap(next.weightOffsets);
        strands.weights.swap(next.weights);
    };
    try {
        internal::synthesize(next, m, progress);
        // Caller-owned memory is filled, never replaced: refuse before anything changes.
        fitsWrapped(strands.offsets, next.offsets);
        fitsWrapped(strands.points, next.points);
        fitsWrapped(strands.widths, next.widths);
    } catch (...) {
        giveBack();
        throw;
    }
    giveBack();
    strands.offsets = std::move(next.offsets);  // a move copies into wrapped memory
    strands.points = std::move(next.points);
    strands.widths = std::move(next.widths);
    internal::StrandsState::setValid(strands, true);
    strands.tagChanged();
}

void resynthesize(Strands& strands, const HairMesh& mesh, const ProgressFn& progress)
{
    ResynthesisOptions o;
    o.progress = progress;
    resynthesize(strands, mesh, o);
}

std::vector<Vec3> layerPoints(const Strands& st, std::size_t i, const HairMesh& mesh)
{
    const internal::MeshData& m = internal::meshData(mesh);
    internal::requireValid(st, "layerPoints");
    if (i >= st.bundleIds.size() || !st.hasEmbedding())
        internal::throwError(ErrorCode::InvalidArgument, "layerPoints: strand ", i,
                             " has no embedding");
    const int32_t b = st.bundleIds[i];
    if (b < 0 || std::size_t(b) >= m.arity.size() ||
        st.weightOffsets[i + 1] - st.weightOffsets[i] != m.arity[b])
        throw Error(ErrorCode::InvalidArgument,
                    "layerPoints: the strand does not belong to this mesh");
    std::vector<Vec3> out(std::size_t(m.tip[b]) + 1, Vec3(0.0));
    const double* w = st.weights.data() + st.weightOffsets[i];
    for (int32_t k = 0; k <= m.tip[b]; ++k) {
        const int32_t* f = m.face(b, k);
        for (int32_t c = 0; c < m.arity[b]; ++c) out[k] += w[c] * m.positions[f[c]];
    }
    return out;
}

Strands::Strands() : mRevision(internal::newTopologyRevision()) {}

void Strands::tagChanged() { mRevision = internal::newTopologyRevision(); }

namespace internal {
void checkSynthesisOptions(const SynthesisOptions& o) { checkSynthesis(o); }
}

} // namespace hairmesh
