// SPDX-License-Identifier: Apache-2.0
// Strand synthesis from the embedding: layer points, then a C1 Catmull-Rom through them.
#include "strands/strands_internal.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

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

struct Scratch {
    std::vector<Vec3> P;     // layer points
    std::vector<double> t;   // knots
    std::vector<Vec3> m;     // tangents, d/dt
};

inline double knotStep(const Vec3& a, const Vec3& b, double alpha)
{
    Vec3 d = b - a;
    double len2 = d.x * d.x + d.y * d.y + d.z * d.z;
    double s = alpha == 0.0 ? 1.0 : (alpha == 0.5 ? std::sqrt(std::sqrt(len2)) : std::sqrt(len2));
    return s > 1e-12 ? s : 1e-12;
}

// Same construction as CatmullRom::build, without allocation.
void buildSpline(Scratch& s, std::size_t n, double alpha)
{
    s.t.resize(n);
    s.m.resize(n);
    s.t[0] = 0.0;
    if (n < 2) { s.m[0] = Vec3(0.0); return; }
    for (std::size_t i = 1; i < n; ++i) s.t[i] = s.t[i - 1] + knotStep(s.P[i - 1], s.P[i], alpha);
    s.m[0] = (s.P[1] - s.P[0]) / (s.t[1] - s.t[0]);
    s.m[n - 1] = (s.P[n - 1] - s.P[n - 2]) / (s.t[n - 1] - s.t[n - 2]);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        double t0 = s.t[i - 1], t1 = s.t[i], t2 = s.t[i + 1];
        s.m[i] = (s.P[i] - s.P[i - 1]) / (t1 - t0) - (s.P[i + 1] - s.P[i - 1]) / (t2 - t0) +
                 (s.P[i + 1] - s.P[i]) / (t2 - t1);
    }
}

} // namespace

namespace {

// The point offsets: a strand's point count depends only on its bundle's tip.
Buffer<int64_t> strandOffsets(const Strands& st, const MeshData& m)
{
    const std::size_t N = st.bundleIds.size();
    const SynthesisOptions& opt = st.synthesis;
    const bool fixedCount = opt.pointsPerStrand > 0;
    const int32_t sps = std::max(1, opt.samplesPerSegment);
    Buffer<int64_t> offsets(N + 1, 0);
    for (std::size_t i = 0; i < N; ++i) {
        int32_t n = m.tip[st.bundleIds[i]];
        int64_t c = fixedCount ? opt.pointsPerStrand : int64_t(n) * sps + 1;
        offsets[i + 1] = offsets[i] + c;
    }
    return offsets;
}

// The cubic Hermite basis h00, h10, h01, h11 at u, in float.
void hermiteBasis(float* h4, double u)
{
    const double u2 = u * u, u3 = u2 * u;
    h4[0] = float(2 * u3 - 3 * u2 + 1);
    h4[1] = float(u3 - 2 * u2 + u);
    h4[2] = float(-2 * u3 + 3 * u2);
    h4[3] = float(u3 - u2);
}

// Hermite basis of the samples inside a span: the same for every strand.
std::vector<float> spanBasis(int32_t sps)
{
    std::vector<float> basis(4 * std::size_t(sps));
    for (int32_t j = 0; j < sps; ++j) hermiteBasis(basis.data() + 4 * j, double(j) / sps);
    return basis;
}

// pointsPerStrand mode: the points' segments and bases depend only on the span count.
struct FixedTable {
    std::vector<int32_t> segment;
    std::vector<float> basis;
    std::vector<int32_t> exact;  // layer index when the point is a layer point, else -1
};

std::vector<FixedTable> fixedTables(const MeshData& m, int64_t count)
{
    int32_t maxTip = 0;
    for (int32_t t : m.tip) maxTip = std::max(maxTip, t);
    std::vector<FixedTable> tables(std::size_t(maxTip) + 1);
    std::vector<uint8_t> used(tables.size(), 0);
    for (int32_t t : m.tip) used[t] = 1;
    for (int32_t n = 1; n <= maxTip; ++n) {
        if (!used[n]) continue;
        FixedTable& tab = tables[n];
        tab.segment.resize(count);
        tab.basis.resize(4 * count);
        tab.exact.assign(count, -1);
        for (int64_t q = 0; q < count; ++q) {
            // Exact rational position q * n / (count - 1), split into segment and fraction.
            int64_t num = q * n, den = count - 1;
            int32_t seg = int32_t(std::min<int64_t>(n - 1, num / den));
            double u = double(num - int64_t(seg) * den) / double(den);
            if (num % den == 0) tab.exact[q] = int32_t(num / den);
            tab.segment[q] = seg;
            hermiteBasis(tab.basis.data() + 4 * q, u);
        }
    }
    return tables;
}

// The last step that may throw (memory, or caller-owned arrays that are too small); the
// arrays keep their memory when it is large enough (re-synthesis frame after frame).
void allocateOutputs(Strands& st, Buffer<int64_t>& offsets)
{
    const std::size_t N = offsets.size() - 1;
    const std::size_t P = std::size_t(offsets[N]);
    if (!st.offsets.ownsMemory()) st.offsets.reserve(N + 1);
    st.points.reserve(3 * P);
    st.widths.reserve(P);
    if (st.offsets.capacity() >= N + 1)
        st.offsets.assign(offsets.begin(), offsets.end());
    else
        st.offsets.swap(offsets);  // new strands (grow): no second copy
    st.points.resize(3 * P);
    st.widths.resize(P);
}

// The strand's layer points (its root's mean value weights applied to each layer's face).
void layerPointsOf(Scratch& s, const MeshData& m, int32_t b, const double* w)
{
    const int32_t a = m.arity[b];
    const int32_t n = m.tip[b];
    s.P.resize(std::size_t(n) + 1);
    for (int32_t k = 0; k <= n; ++k) {
        const int32_t* f = m.face(b, k);
        Vec3 p(0.0);
        for (int32_t c = 0; c < a; ++c) p += w[c] * m.positions[f[c]];
        s.P[k] = p;
    }
}

// samplesPerSegment mode: sps points per span from the span basis, then the layer points
// exactly (basis rounding must not move them).
void writeSampled(float* out, const Scratch& s, int32_t n, int32_t sps, const float* basis)
{
    for (int32_t seg = 0; seg < n; ++seg) {
        const double h = s.t[seg + 1] - s.t[seg];
        const Vec3 p0 = s.P[seg], p1 = s.P[seg + 1];
        const Vec3 m0 = s.m[seg] * h, m1 = s.m[seg + 1] * h;
        const float c[12] = {float(p0.x), float(p0.y), float(p0.z), float(m0.x),
                             float(m0.y), float(m0.z), float(p1.x), float(p1.y),
                             float(p1.z), float(m1.x), float(m1.y), float(m1.z)};
        float* o = out + 3 * std::size_t(seg) * sps;
        for (int32_t j = 0; j < sps; ++j) {
            const float* h4 = basis + 4 * j;
            for (int d = 0; d < 3; ++d)
                o[3 * j + d] =
                    h4[0] * c[d] + h4[1] * c[3 + d] + h4[2] * c[6 + d] + h4[3] * c[9 + d];
        }
    }
    for (int32_t k = 0; k <= n; ++k) {
        float* o = out + 3 * std::size_t(k) * sps;
        o[0] = float(s.P[k].x);
        o[1] = float(s.P[k].y);
        o[2] = float(s.P[k].z);
    }
}

// pointsPerStrand mode: each point from its precomputed segment and basis; layer points
// exactly, as in the other mode.
void writeFixed(float* out, const Scratch& s, const FixedTable& tab, int64_t count)
{
    for (int64_t q = 0; q < count; ++q) {
        const int32_t seg = tab.segment[q];
        const float* h4 = tab.basis.data() + 4 * q;
        const double h = s.t[seg + 1] - s.t[seg];
        const Vec3 p0 = s.P[seg], p1 = s.P[seg + 1];
        const Vec3 m0 = s.m[seg] * h, m1 = s.m[seg + 1] * h;
        out[3 * q] = float(h4[0] * p0.x + h4[1] * m0.x + h4[2] * p1.x + h4[3] * m1.x);
        out[3 * q + 1] = float(h4[0] * p0.y + h4[1] * m0.y + h4[2] * p1.y + h4[3] * m1.y);
        out[3 * q + 2] = float(h4[0] * p0.z + h4[1] * m0.z + h4[2] * p1.z + h4[3] * m1.z);
        if (tab.exact[q] >= 0) {
            const Vec3& e = s.P[tab.exact[q]];
            out[3 * q] = float(e.x);
            out[3 * q + 1] = float(e.y);
            out[3 * q + 2] = float(e.z);
        }
    }
}

// Widths from root to tip, linear in the point index.
void writeWidths(float* wid, int64_t count, float w0, float w1)
{
    const float inv = count > 1 ? 1.0f / float(count - 1) : 0.0f;
    for (int64_t q = 0; q < count; ++q) {
        float f = float(q) * inv;
        wid[q] = w0 + (w1 - w0) * f;
    }
}

} // namespace

// Offsets and tables first, then the outputs (all allocation before any write, so a failure
// leaves st as it was), then each strand: layer points, spline, points, widths.
void synthesize(Strands& st, const MeshData& m, const ProgressFn& progress)
{
    const std::size_t N = st.bundleIds.size();
    const SynthesisOptions& opt = st.synthesis;
    const double alpha = splineAlpha(opt.spline);
    const bool fixedCount = opt.pointsPerStrand > 0;
    const int32_t sps = std::max(1, opt.samplesPerSegment);
    Buffer<int64_t> offsets = strandOffsets(st, m);
    const std::vector<float> basis = spanBasis(sps);
    const std::vector<FixedTable> tables =
        fixedCount ? fixedTables(m, opt.pointsPerStrand) : std::vector<FixedTable>();
    allocateOutputs(st, offsets);

    const float w0 = opt.rootWidth, w1 = opt.tipWidth;
    parallelChunks(N, 1024, progress, 0.0, 1.0, [&](std::size_t begin, std::size_t end) {
        Scratch s;
        for (std::size_t i = begin; i < end; ++i) {
            const int32_t b = st.bundleIds[i];
            const int32_t n = m.tip[b];
            layerPointsOf(s, m, b, st.weights.data() + st.weightOffsets[i]);
            buildSpline(s, std::size_t(n) + 1, alpha);
            float* out = st.points.data() + 3 * st.offsets[i];
            float* wid = st.widths.data() + st.offsets[i];
            const int64_t count = st.offsets[i + 1] - st.offsets[i];
            if (n == 0) {
                for (int64_t q = 0; q < count; ++q) {
                    out[3 * q] = float(s.P[0].x);
                    out[3 * q + 1] = float(s.P[0].y);
                    out[3 * q + 2] = float(s.P[0].z);
                    wid[q] = w0;
                }
                continue;
            }
            if (!fixedCount)
                writeSampled(out, s, n, sps, basis.data());
            else
                writeFixed(out, s, tables[n], count);
            writeWidths(wid, count, w0, w1);
        }
    });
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

void resynthesize(Strands& strands, const HairMesh& mesh, const ProgressFn& progress)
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
    if (!progress) {
        // Nothing can interrupt synthesis without a progress callback (every check is done and
        // it allocates before it writes), so it fills the strands' own arrays: their memory
        // stays put frame after frame.
        internal::synthesize(strands, m, {});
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
    strands.tagChanged();
}

std::vector<Vec3> layerPoints(const Strands& st, std::size_t i, const HairMesh& mesh)
{
    const internal::MeshData& m = internal::meshData(mesh);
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
