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
// calling thread between calls (rebuilt when the options or the mesh's largest tip change), so
// re-synthesis frame after frame allocates nothing.
struct Tables {
    int32_t sps = -1;
    int64_t count = -1;
    int32_t maxTip = -1;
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

// Per-thread rows of one lane group; they grow to the largest bundle seen and stay.
struct Lanes {
    std::vector<double> store;
    std::vector<float> tile;  // the group's points, (point, axis) rows of kLanes
    double *w = nullptr, *px = nullptr, *py = nullptr, *pz = nullptr, *t = nullptr,
           *mx = nullptr, *my = nullptr, *mz = nullptr;
    void reserve(int32_t arity, int32_t tip, int64_t count)
    {
        const std::size_t rows = std::size_t(tip) + 1, need = (std::size_t(arity) + 7 * rows);
        if (store.size() < need * kLanes) store.resize(need * kLanes);
        if (tile.size() < 3 * std::size_t(count) * kLanes)
            tile.resize(3 * std::size_t(count) * kLanes);
        double* p = store.data();
        w = p;
        p += std::size_t(arity) * kLanes;
        double** rowsOf[7] = {&px, &py, &pz, &t, &mx, &my, &mz};
        for (double** r : rowsOf) {
            *r = p;
            p += rows * kLanes;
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
        double* __restrict x = s.px + k * kLanes;
        double* __restrict y = s.py + k * kLanes;
        double* __restrict z = s.pz + k * kLanes;
        for (int l = 0; l < kLanes; ++l) x[l] = y[l] = z[l] = 0.0;
        for (int32_t c = 0; c < a; ++c) {
            const Vec3 v = m.positions[f[c]];
            const double* __restrict w = s.w + c * kLanes;
            for (int l = 0; l < kLanes; ++l) {
                x[l] += w[l] * v.x;
                y[l] += w[l] * v.y;
                z[l] += w[l] * v.z;
            }
        }
    }
}

// Knots of rows 0..n: steps |dP|^alpha (kAlpha 0: 1, 1: |dP|^0.5, 2: |dP|), at least 1e-12.
template <int kAlpha> HAIRMESH_SYNTH_KERNEL void groupKnots(Lanes& s, int32_t n)
{
    double* __restrict t = s.t;
    const double* __restrict px = s.px;
    const double* __restrict py = s.py;
    const double* __restrict pz = s.pz;
    for (int l = 0; l < kLanes; ++l) t[l] = 0.0;
    for (int32_t i = 1; i <= n; ++i) {
        const int c = i * kLanes, p = c - kLanes;
        for (int l = 0; l < kLanes; ++l) {
            const double dx = px[c + l] - px[p + l], dy = py[c + l] - py[p + l],
                         dz = pz[c + l] - pz[p + l];
            const double len2 = dx * dx + dy * dy + dz * dz;
            double k = kAlpha == 0 ? 1.0
                                   : (kAlpha == 1 ? std::sqrt(std::sqrt(len2)) : std::sqrt(len2));
            k = k > 1e-12 ? k : 1e-12;
            t[c + l] = t[p + l] + k;
        }
    }
}

// Knots and Barry-Goldman tangents d/dt of rows 0..n, n >= 1.
HAIRMESH_SYNTH_KERNEL void groupSpline(Lanes& s, int32_t n, double alpha)
{
    if (alpha == 0.0)
        groupKnots<0>(s, n);
    else if (alpha == 0.5)
        groupKnots<1>(s, n);
    else
        groupKnots<2>(s, n);
    const double* __restrict t = s.t;
    const double* __restrict px = s.px;
    const double* __restrict py = s.py;
    const double* __restrict pz = s.pz;
    double* const m3[3] = {s.mx, s.my, s.mz};
    const double* const p3[3] = {px, py, pz};
    for (int d = 0; d < 3; ++d) {
        double* __restrict mm = m3[d];
        const double* __restrict P = p3[d];
        const int last = n * kLanes, prev = last - kLanes;
        for (int l = 0; l < kLanes; ++l) {
            mm[l] = (P[kLanes + l] - P[l]) / (t[kLanes + l] - t[l]);
            mm[last + l] = (P[last + l] - P[prev + l]) / (t[last + l] - t[prev + l]);
        }
        for (int32_t i = 1; i < n; ++i) {
            const int a = (i - 1) * kLanes, c = i * kLanes, e = (i + 1) * kLanes;
            for (int l = 0; l < kLanes; ++l) {
                const double t0 = t[a + l], t1 = t[c + l], t2 = t[e + l];
                mm[c + l] = (P[c + l] - P[a + l]) / (t1 - t0) - (P[e + l] - P[a + l]) / (t2 - t0) +
                            (P[e + l] - P[c + l]) / (t2 - t1);
            }
        }
    }
}

// samplesPerSegment mode into the tile: sps points per span from the span basis (in float),
// then the layer points exactly (basis rounding must not move them).
HAIRMESH_SYNTH_KERNEL void groupSampled(Lanes& s, int32_t n, int32_t sps, const float* basis)
{
    float* __restrict tile = s.tile.data();
    const double* const p3[3] = {s.px, s.py, s.pz};
    const double* const m3[3] = {s.mx, s.my, s.mz};
    for (int32_t seg = 0; seg < n; ++seg) {
        const int a = seg * kLanes, e = a + kLanes;
        for (int d = 0; d < 3; ++d) {
            const double* __restrict P = p3[d];
            const double* __restrict M = m3[d];
            float c0[kLanes], c1[kLanes], c2[kLanes], c3[kLanes];
            for (int l = 0; l < kLanes; ++l) {
                const double h = s.t[e + l] - s.t[a + l];
                c0[l] = float(P[a + l]);
                c1[l] = float(M[a + l] * h);
                c2[l] = float(P[e + l]);
                c3[l] = float(M[e + l] * h);
            }
            for (int32_t j = 0; j < sps; ++j) {
                const float* h4 = basis + 4 * j;
                float* __restrict o = tile + (3 * (std::size_t(seg) * sps + j) + d) * kLanes;
                for (int l = 0; l < kLanes; ++l)
                    o[l] = h4[0] * c0[l] + h4[1] * c1[l] + h4[2] * c2[l] + h4[3] * c3[l];
            }
        }
    }
    for (int32_t k = 0; k <= n; ++k)
        for (int d = 0; d < 3; ++d) {
            float* __restrict o = tile + (3 * std::size_t(k) * sps + d) * kLanes;
            for (int l = 0; l < kLanes; ++l) o[l] = float(p3[d][k * kLanes + l]);
        }
}

// pointsPerStrand mode into the tile: each point from its precomputed segment and basis (in
// double, as the scalar code), layer points exactly.
HAIRMESH_SYNTH_KERNEL void groupFixed(Lanes& s, const FixedTable& tab, int64_t count)
{
    float* __restrict tile = s.tile.data();
    const double* const p3[3] = {s.px, s.py, s.pz};
    const double* const m3[3] = {s.mx, s.my, s.mz};
    for (int64_t q = 0; q < count; ++q) {
        const int32_t seg = tab.segment[std::size_t(q)];
        const float* h4 = tab.basis.data() + 4 * q;
        const double b0 = h4[0], b1 = h4[1], b2 = h4[2], b3 = h4[3];
        const int a = seg * kLanes, e = a + kLanes;
        const int32_t ex = tab.exact[std::size_t(q)];
        for (int d = 0; d < 3; ++d) {
            const double* __restrict P = p3[d];
            const double* __restrict M = m3[d];
            float* __restrict o = tile + (3 * std::size_t(q) + d) * kLanes;
            if (ex >= 0) {
                for (int l = 0; l < kLanes; ++l) o[l] = float(P[ex * kLanes + l]);
                continue;
            }
            for (int l = 0; l < kLanes; ++l) {
                const double h = s.t[e + l] - s.t[a + l];
                o[l] = float(b0 * P[a + l] + b1 * (M[a + l] * h) + b2 * P[e + l] +
                             b3 * (M[e + l] * h));
            }
        }
    }
}

// Widths from root to tip, linear in the point index.
HAIRMESH_SYNTH_KERNEL void writeWidths(float* __restrict wid, int64_t count, float w0, float w1)
{
    const float inv = count > 1 ? 1.0f / float(count - 1) : 0.0f;
    for (int64_t q = 0; q < count; ++q) {
        float f = float(q) * inv;
        wid[q] = w0 + (w1 - w0) * f;
    }
}

// Strands [i0, i0 + lanes) of one bundle: weights into the lane rows (the unused lanes repeat
// the last strand), layer points, spline, the tile, then each strand's points and widths.
HAIRMESH_SYNTH_KERNEL void synthesizeGroup(const SynthRun& run, Lanes& s, std::size_t i0,
                                           int lanes)
{
    const MeshData& m = *run.m;
    const Strands& st = *run.st;
    const int32_t b = st.bundleIds[i0];
    const int32_t a = m.arity[b], n = m.tip[b];
    const int64_t count = st.offsets[i0 + 1] - st.offsets[i0];
    s.reserve(a, n, count);
    for (int l = 0; l < kLanes; ++l) {
        const std::size_t i = i0 + std::size_t(std::min(l, lanes - 1));
        const double* w = st.weights.data() + st.weightOffsets[i];
        for (int32_t c = 0; c < a; ++c) s.w[c * kLanes + l] = w[c];
    }
    groupLayerPoints(s, m, b);
    if (n == 0) {  // a bundle without layers: every point is the root
        for (int64_t q = 0; q < count; ++q)
            for (int d = 0; d < 3; ++d) {
                const double* P = d == 0 ? s.px : d == 1 ? s.py : s.pz;
                float* o = s.tile.data() + (3 * std::size_t(q) + d) * kLanes;
                for (int l = 0; l < kLanes; ++l) o[l] = float(P[l]);
            }
    } else {
        groupSpline(s, n, run.alpha);
        if (!run.fixedCount)
            groupSampled(s, n, run.sps, run.tab->spanBasis.data());
        else
            groupFixed(s, run.tab->fixed[std::size_t(n)], count);
    }
    const float* tile = s.tile.data();
    for (int l = 0; l < lanes; ++l) {
        const int64_t off = st.offsets[i0 + std::size_t(l)];
        float* __restrict out = run.points + 3 * off;
        for (int64_t k = 0; k < 3 * count; ++k) out[k] = tile[std::size_t(k) * kLanes + l];
        float* wid = run.widths + off;
        if (n == 0)
            std::fill(wid, wid + count, run.w0);
        else
            writeWidths(wid, count, run.w0, run.w1);
    }
}

// Strands [begin, end): runs of one bundle, kLanes strands a group.
HAIRMESH_SYNTH_KERNEL void synthesizeChunkBody(const SynthRun& run, std::size_t begin,
                                               std::size_t end)
{
    static thread_local Lanes lanes;
    const Buffer<int32_t>& bundle = run.st->bundleIds;
    for (std::size_t i = begin; i < end;) {
        std::size_t j = i + 1;
        while (j < end && j - i < std::size_t(kLanes) && bundle[j] == bundle[i]) ++j;
        synthesizeGroup(run, lanes, i, int(j - i));
        i = j;
    }
}

using ChunkFn = void (*)(const SynthRun&, std::size_t, std::size_t);

void synthesizeChunkBaseline(const SynthRun& run, std::size_t b, std::size_t e)
{
    synthesizeChunkBody(run, b, e);
}

#if HAIRMESH_SIMD_DISPATCH
// The same code for wider vectors (util/simd.hpp); no FMA, so the bits stay the baseline's.
HAIRMESH_TARGET_AVX2 __attribute__((flatten)) void synthesizeChunkAvx2(const SynthRun& run,
                                                                       std::size_t b,
                                                                       std::size_t e)
{
    synthesizeChunkBody(run, b, e);
}
HAIRMESH_TARGET_AVX512 __attribute__((flatten)) void
synthesizeChunkAvx512(const SynthRun& run, std::size_t b, std::size_t e)
{
    synthesizeChunkBody(run, b, e);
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
