// The style stack: operations applied strand by strand in the mesh frame (paper 3.4), and
// hair groups (paper 4).
#include "style/style_internal.hpp"
#include "style/kernels.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"
#include "util/simd.hpp"

#include <hairmesh/mesh.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>

namespace hairmesh {

double Ramp::evaluate(double x) const
{
    if (t.empty()) return 1.0;
    if (x <= t.front()) return v.front();
    if (x >= t.back()) return v.back();
    std::size_t k = std::size_t(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    const double t0 = t[k - 1], t1 = t[k];
    const double u = t1 > t0 ? (x - t0) / (t1 - t0) : 1.0;
    return v[k - 1] + u * (v[k] - v[k - 1]);
}

namespace {

const char* opName(StyleOpType t)
{
    switch (t) {
    case StyleOpType::Curl: return "curl";
    case StyleOpType::Wave: return "wave";
    case StyleOpType::Frizz: return "frizz";
    case StyleOpType::Noise: return "noise";
    case StyleOpType::Clump: return "clump";
    case StyleOpType::Length: return "length";
    case StyleOpType::Twist: return "twist";
    case StyleOpType::Strays: return "strays";
    }
    return "?";
}

[[noreturn]] void bad(std::size_t i, const StyleOp& op, const std::string& what)
{
    throw Error(ErrorCode::InvalidArgument,
                "style operation " + std::to_string(i) + " (" + opName(op.type) + "): " + what);
}

void checkRange(std::size_t i, const StyleOp& op, const char* name, double v, double lo, double hi)
{
    if (!std::isfinite(v) || v < lo || v > hi)
        bad(i, op,
            std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], not " + std::to_string(v));
}

Ramp defaultRamp(StyleOpType t)
{
    switch (t) {
    case StyleOpType::Clump:
    case StyleOpType::Twist: return Ramp::linear(0.0, 1.0);
    case StyleOpType::Length: return Ramp::constant(1.0);
    default: return Ramp{{0.0, 0.1}, {0.0, 1.0}};
    }
}

// Random streams of the style (one per use).
enum Stream : uint64_t {
    kOpSeed = 101,
    kRadius = 1,
    kFrequency = 2,
    kPhase = 3,
    kAngle = 4,
    kNoiseSeed = 5,
    kCut = 6,
    kStray = 7,
    kLeader = 8,
    kBundleNoise = 9
};

// Curves a clump or twist pulls towards / turns around, and which one each strand uses.
struct Centres {
    Strands curves;
    std::vector<int32_t> ofStrand;  // per strand; -1: none
};

struct Prepared {
    const StyleOp* op = nullptr;
    uint64_t seed = 0;
    Ramp ramp;
    std::vector<double> bundleWeight;  // per bundle
    std::vector<int32_t> groups;       // sorted
    bool invert = false;
    std::shared_ptr<Centres> centres;
};

double maskWeight(const Prepared& p, const Strands& st, std::size_t i)
{
    double w = p.bundleWeight[std::size_t(st.bundleIds[i])];
    if (!p.groups.empty()) {
        const int32_t g = st.groupIds.empty() ? 0 : st.groupIds[i];
        if (!std::binary_search(p.groups.begin(), p.groups.end(), g)) w = 0.0;
    }
    return p.invert ? 1.0 - w : w;
}

inline bool inGroup(const Strands& st, std::size_t i, int32_t onlyGroup)
{
    return onlyGroup < 0 || (st.groupIds.empty() ? 0 : st.groupIds[i]) == onlyGroup;
}

// The strand's root from its embedding (not its first point, which a style may have moved).
Vec3 embeddedRoot(const Strands& st, const internal::MeshData& m, std::size_t i)
{
    const int32_t b = st.bundleIds[i];
    const int32_t* f = m.face(b, 0);
    const double* w = st.weights.data() + st.weightOffsets[i];
    Vec3 p(0.0);
    for (int32_t c = 0; c < m.arity[b]; ++c) p += w[c] * m.positions[f[c]];
    return p;
}

// Centre curves for the strands of onlyGroup (all when < 0); leaders come from that group too.
std::shared_ptr<Centres> makeCentres(const Strands& st, const internal::MeshData& m, int32_t clumps,
                                     uint64_t seed, int32_t onlyGroup)
{
    using namespace internal;
    auto c = std::make_shared<Centres>();
    const std::size_t N = st.strandCount();
    c->ofStrand.assign(N, -1);
    if (clumps == 0) {
        c->curves = bundleCentres(m, st.synthesis);
        for (std::size_t i = 0; i < N; ++i) c->ofStrand[i] = st.bundleIds[i];
        return c;
    }
    // Leaders: per bundle the `clumps` strands with the smallest keys (counting sort by bundle).
    const std::size_t B = m.bundleCount();
    std::vector<int64_t> start(B + 1, 0);
    for (std::size_t i = 0; i < N; ++i)
        if (inGroup(st, i, onlyGroup)) ++start[std::size_t(st.bundleIds[i]) + 1];
    for (std::size_t b = 0; b < B; ++b) start[b + 1] += start[b];
    std::vector<int64_t> order(static_cast<std::size_t>(start[B])),
        fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < N; ++i)
        if (inGroup(st, i, onlyGroup))
            order[std::size_t(fill[std::size_t(st.bundleIds[i])]++)] = int64_t(i);
    std::vector<int64_t> leaders;
    std::vector<int64_t> leaderStart(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) {
        auto first = order.begin() + start[b], last = order.begin() + start[b + 1];
        const std::size_t k = std::min<std::size_t>(std::size_t(clumps), std::size_t(last - first));
        auto key = [&](int64_t i) { return hash3(seed, kLeader, uint64_t(i)); };
        std::partial_sort(first, first + std::ptrdiff_t(k), last, [&](int64_t a, int64_t bb) {
            const uint64_t ka = key(a), kb = key(bb);
            return ka < kb || (ka == kb && a < bb);
        });
        leaders.insert(leaders.end(), first, first + std::ptrdiff_t(k));
        leaderStart[b + 1] = int64_t(leaders.size());
    }
    Strands& L = c->curves;
    L.synthesis = st.synthesis;
    L.weightOffsets.assign(leaders.size() + 1, 0);
    for (std::size_t l = 0; l < leaders.size(); ++l) {
        const std::size_t i = std::size_t(leaders[l]);
        L.bundleIds.push_back(st.bundleIds[i]);
        L.weights.insert(L.weights.end(), st.weights.begin() + st.weightOffsets[i],
                         st.weights.begin() + st.weightOffsets[i + 1]);
        L.weightOffsets[l + 1] = int64_t(L.weights.size());
    }
    L.groupIds.assign(leaders.size(), 0);
    synthesize(L, m, {});
    std::vector<Vec3> leaderRoot(leaders.size());
    for (std::size_t l = 0; l < leaders.size(); ++l)
        leaderRoot[l] = embeddedRoot(st, m, std::size_t(leaders[l]));
    // Nearest leader of the same bundle, by root position.
    parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t i = b0; i < e0; ++i) {
            if (!inGroup(st, i, onlyGroup)) continue;
            const std::size_t b = std::size_t(st.bundleIds[i]);
            const Vec3 r = embeddedRoot(st, m, i);
            double best = std::numeric_limits<double>::infinity();
            for (int64_t l = leaderStart[b]; l < leaderStart[b + 1]; ++l) {
                const Vec3 d = r - leaderRoot[std::size_t(l)];
                const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if (d2 < best) {
                    best = d2;
                    c->ofStrand[i] = int32_t(l);
                }
            }
        }
    });
    return c;
}

// Per-thread buffers for one strand, structure of arrays (see kernels.hpp).
struct Work {
    enum Array {
        kBx, kBy, kBz,  // the unstyled points
        kPx, kPy, kPz,  // the styled points
        kTx, kTy, kTz, kNx, kNy, kNz, kQx, kQy, kQz,  // the frame T, N, B
        kS, kT, kA,                                   // arc length, s / length, ramp
        kU, kV, kW, kX, kCx, kCy, kCz, kSeg,          // scratch, centre curve, segments
        kArrays
    };
    std::vector<double> store;
    std::size_t cap = 0;
    double* v[kArrays] = {};
    std::vector<Vec3> base;  // for the scalar frame
    internal::StrandFrame frame;
    void reserve(std::size_t n)
    {
        if (n <= cap) return;
        cap = (n + 7) / 8 * 8;
        store.assign(std::size_t(kArrays) * cap, 0.0);
        for (int k = 0; k < kArrays; ++k) v[k] = store.data() + std::size_t(k) * cap;
    }
};

// Fill cx, cy, cz with the centre curve samples (interpolated at the cut tip) for strand i.
bool loadCentre(double* cx, double* cy, double* cz, const Centres& c, std::size_t i,
                std::size_t n, double tipIndex)
{
    const int32_t k = c.ofStrand[i];
    if (k < 0) return false;
    const Strands& L = c.curves;
    const float* q = L.points.data() + 3 * L.offsets[std::size_t(k)];
    const std::size_t m = std::size_t(L.offsets[std::size_t(k) + 1] - L.offsets[std::size_t(k)]);
    for (std::size_t j = 0; j + 1 < n; ++j) {
        cx[j] = q[3 * j];
        cy[j] = q[3 * j + 1];
        cz[j] = q[3 * j + 2];
    }
    // The tip: at its base index (fractional after a cut).
    const std::size_t j0 = std::min(m - 1, std::size_t(tipIndex));
    const std::size_t j1 = std::min(m - 1, j0 + 1);
    const double u = tipIndex - double(j0);
    const Vec3 a(q[3 * j0], q[3 * j0 + 1], q[3 * j0 + 2]),
        b(q[3 * j1], q[3 * j1 + 1], q[3 * j1 + 2]);
    const Vec3 tip = a + u * (b - a);
    cx[n - 1] = tip.x;
    cy[n - 1] = tip.y;
    cz[n - 1] = tip.z;
    return true;
}

inline Vec3 load3(double* const* v, int k, std::size_t j)
{
    return Vec3(v[k][j], v[k + 1][j], v[k + 2][j]);
}
inline void store3(double* const* v, int k, std::size_t j, const Vec3& p)
{
    v[k][j] = p.x;
    v[k + 1][j] = p.y;
    v[k + 2][j] = p.z;
}

// Everything a styling pass reads, shared by its chunks.
struct StyleRun {
    const Strands* st;
    const internal::MeshData* m;
    const internal::FaceFrames* ff;
    const internal::BundleRefs* refs;
    const std::vector<Prepared>* ops;
    int32_t onlyGroup;
    bool needFrame, inPlace;
    float* outP;
    float* outW;
    int64_t* counts;
};

// The frame of strand i (n0 unstyled points; n after cuts, tip at tipIndex) into w.
inline void strandFrameInto(Work& w, const StyleRun& run, std::size_t i, std::size_t n0,
                            std::size_t n, double tipIndex, double length)
{
    using namespace internal;
    double* const* v = w.v;
    const int32_t b = run.st->bundleIds[i];
    const BundleRefs& refs = *run.refs;
    const std::size_t r0 = std::size_t(refs.offset[std::size_t(b)]);
    const double eps = 1e-12 * (1.0 + length);
    const bool ok =
        std::size_t(refs.offset[std::size_t(b) + 1]) - r0 == n0 &&
        kernels::frameSoA(v[Work::kBx], v[Work::kBy], v[Work::kBz], n0, refs.x.data() + r0,
                          refs.y.data() + r0, refs.z.data() + r0, eps * eps, v[Work::kTx],
                          v[Work::kTy], v[Work::kTz], v[Work::kNx], v[Work::kNy], v[Work::kNz],
                          v[Work::kQx], v[Work::kQy], v[Work::kQz], v[Work::kU]);
    if (!ok) {  // a degenerate tangent or normal somewhere: the frame with its fallbacks
        w.base.resize(n0);
        for (std::size_t j = 0; j < n0; ++j) w.base[j] = load3(v, Work::kBx, j);
        w.frame.length = length;
        strandFrameVectors(w.frame, *run.ff, *run.m, b, run.st->synthesis, w.base.data(), n0);
        for (std::size_t j = 0; j < n0; ++j) {
            store3(v, Work::kTx, j, w.frame.T[j]);
            store3(v, Work::kNx, j, w.frame.N[j]);
            store3(v, Work::kQx, j, w.frame.B[j]);
        }
    }
    if (n < n0) {  // cut before: the tip's frame at its base index
        const double u = tipIndex - double(n - 2);
        const std::size_t j = n - 1;
        const Vec3 T0 = load3(v, Work::kTx, j - 1), T1 = load3(v, Work::kTx, j);
        const Vec3 N0 = load3(v, Work::kNx, j - 1), N1 = load3(v, Work::kNx, j);
        const Vec3 T = glm::normalize(T0 + u * (T1 - T0));
        const Vec3 nn = N0 + u * (N1 - N0);
        const Vec3 N = glm::normalize(nn - glm::dot(nn, T) * T);
        store3(v, Work::kTx, j, T);
        store3(v, Work::kNx, j, N);
        store3(v, Work::kQx, j, glm::cross(T, N));
    }
}

// Style strands [b0, e0) (one chunk). In place, the chunk packs its (possibly cut) strands from
// its first offset on: a strand never writes past its own old end, so later strands of the
// chunk are intact. Inlined into one function per instruction set (see pickChunkFn).
template <internal::kernels::HashMode kHash>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void styleChunkBody(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    using namespace internal;
    const Strands& st = *run.st;
    Work w;
    int64_t pos = st.offsets[b0];
    for (std::size_t i = b0; i < e0; ++i) {
        const int64_t off = st.offsets[i];
        const std::size_t n0 = std::size_t(st.offsets[i + 1] - off);
        std::size_t n = n0;
        const float* src = st.points.data() + 3 * off;
        const float* srcW = st.widths.data() + off;
        const int64_t at = run.inPlace ? pos : off;
        float* dst = run.outP + 3 * at;
        float* dstW = run.outW + at;
        run.counts[i] = int64_t(n);
        if (!inGroup(st, i, run.onlyGroup) || n < 2) {
            if (dst != src) {  // forward copies: dst is never after src
                std::copy(src, src + 3 * n, dst);
                std::copy(srcW, srcW + n, dstW);
            }
            pos += int64_t(n);
            continue;
        }
        w.reserve(n);
        double* const* v = w.v;
        double* const bx = v[Work::kBx];
        double* const by = v[Work::kBy];
        double* const bz = v[Work::kBz];
        double* const px = v[Work::kPx];
        double* const py = v[Work::kPy];
        double* const pz = v[Work::kPz];
        double* const S = v[Work::kS];
        double* const t = v[Work::kT];
        double* const a = v[Work::kA];
        double* const seg = v[Work::kSeg];
        for (std::size_t j = 0; j < n; ++j) {
            bx[j] = src[3 * j];
            by[j] = src[3 * j + 1];
            bz[j] = src[3 * j + 2];
        }
        std::copy(bx, bx + n, px);
        std::copy(by, by + n, py);
        std::copy(bz, bz + n, pz);
        if (dstW != srcW) std::copy(srcW, srcW + n, dstW);
        // Arc length along the unstyled strand (strandArcLength).
        kernels::segmentLengths(bx, by, bz, n, seg);
        S[0] = 0.0;
        for (std::size_t j = 1; j < n; ++j) S[j] = S[j - 1] + seg[j];
        const double length = S[n - 1];
        const double inv = length > 0.0 ? 1.0 / length : 0.0;
        for (std::size_t j = 0; j < n; ++j) t[j] = S[j] * inv;
        bool haveFrame = false;
        double tipIndex = double(n - 1);  // base index of the (possibly cut) tip
        for (const Prepared& p : *run.ops) {
            const StyleOp& op = *p.op;
            const double weight = op.amount * maskWeight(p, st, i);
            if (weight == 0.0) continue;
            const uint64_t sd = p.seed;
            if (run.needFrame && !haveFrame && op.type != StyleOpType::Clump &&
                op.type != StyleOpType::Length && op.type != StyleOpType::Twist) {
                strandFrameInto(w, run, i, n0, n, tipIndex, length);
                haveFrame = true;
            }
            const double* const Nx = v[Work::kNx];
            const double* const Ny = v[Work::kNy];
            const double* const Nz = v[Work::kNz];
            const double* const Qx = v[Work::kQx];
            const double* const Qy = v[Work::kQy];
            const double* const Qz = v[Work::kQz];
            double* const U = v[Work::kU];
            double* const V = v[Work::kV];
            double* const W = v[Work::kW];
            double* const X = v[Work::kX];
            kernels::rampArray(p.ramp, t, n, weight, a);
            switch (op.type) {
            case StyleOpType::Curl: {
                const double r =
                    op.radius * (1.0 + op.variation * (2.0 * uniform01(sd, kRadius, i) - 1.0));
                const double uf = uniform01(sd, kFrequency, i);
                const double f = op.frequency * (1.0 + op.variation * (2.0 * uf - 1.0));
                const double ph = kTwoPi * uniform01(sd, kPhase, i);
                kernels::sinCosArray(S, n, kTwoPi * f, ph, U, V);
                kernels::addCircle(px, py, pz, Nx, Ny, Nz, Qx, Qy, Qz, a, r, U, V, n);
                break;
            }
            case StyleOpType::Wave: {
                const double A =
                    op.amplitude * (1.0 + op.variation * (2.0 * uniform01(sd, kRadius, i) - 1.0));
                const double uf = uniform01(sd, kFrequency, i);
                const double f = op.frequency * (1.0 + op.variation * (2.0 * uf - 1.0));
                const double ph = kTwoPi * uniform01(sd, kPhase, i);
                const double psi =
                    (op.angle + op.angleVariation * (2.0 * uniform01(sd, kAngle, i) - 1.0)) *
                    (kTwoPi / 360.0);
                const double cp = std::cos(psi), sp = std::sin(psi);
                kernels::sinCosArray(S, n, kTwoPi * f, ph, U, V);
                kernels::addWave(px, py, pz, Nx, Ny, Nz, Qx, Qy, Qz, a, A, U, cp, sp, n);
                break;
            }
            case StyleOpType::Frizz:
            case StyleOpType::Strays:
            case StyleOpType::Noise: {
                if (op.type == StyleOpType::Strays && !(uniform01(sd, kStray, i) < op.fraction))
                    break;
                const bool three = op.type == StyleOpType::Noise;
                for (std::size_t j = 0; j < n; ++j) X[j] = S[j] * op.frequency;
                std::fill(U, U + n, 0.0);
                std::fill(V, V + n, 0.0);
                if (three) std::fill(W, W + n, 0.0);
                const uint64_t ss = hash3(sd, kNoiseSeed, i);
                const double c = three ? op.correlation : 0.0;
                const double own = std::sqrt(1.0 - c), shared = std::sqrt(c);
                const uint64_t bs = hash3(sd, kBundleNoise, uint64_t(st.bundleIds[i]));
                if (own > 0.0) {
                    kernels::fractalNoise<true, kHash>(U, V, X, n, ss, 0, op.octaves, op.lacunarity,
                                                op.gain, own);
                    if (three)
                        kernels::fractalNoise<false, kHash>(W, nullptr, X, n, ss, 1, op.octaves,
                                                     op.lacunarity, op.gain, own);
                }
                if (shared > 0.0) {
                    kernels::fractalNoise<true, kHash>(U, V, X, n, bs, 0, op.octaves, op.lacunarity,
                                                op.gain, shared);
                    kernels::fractalNoise<false, kHash>(W, nullptr, X, n, bs, 1, op.octaves,
                                                 op.lacunarity, op.gain, shared);
                }
                kernels::addNoise(px, py, pz, Nx, Ny, Nz, Qx, Qy, Qz, a, op.amplitude, U, V, n);
                if (three)
                    kernels::addAlong(px, py, pz, v[Work::kTx], v[Work::kTy], v[Work::kTz], a,
                                      op.amplitude, W, n);
                break;
            }
            case StyleOpType::Clump: {
                double* const cx = v[Work::kCx];
                double* const cy = v[Work::kCy];
                double* const cz = v[Work::kCz];
                if (!loadCentre(cx, cy, cz, *p.centres, i, n, tipIndex)) break;
                kernels::clumpTowards(px, py, pz, cx, cy, cz, a, t, op.tightness, op.tipSpread,
                                      n);
                break;
            }
            case StyleOpType::Twist: {
                double* const cx = v[Work::kCx];
                double* const cy = v[Work::kCy];
                double* const cz = v[Work::kCz];
                if (!loadCentre(cx, cy, cz, *p.centres, i, n, tipIndex)) break;
                kernels::sinCosArray(a, n, kTwoPi * op.turns, 0.0, U, V);
                kernels::twistAround(px, py, pz, cx, cy, cz, U, V, X, W, seg, n);
                break;
            }
            case StyleOpType::Length: {
                double keep = op.fraction * (1.0 - op.variation * uniform01(sd, kCut, i));
                keep = 1.0 - std::min(1.0, weight) * (1.0 - keep);
                if (keep >= 1.0) break;
                kernels::segmentLengths(px, py, pz, n, seg);  // computed once
                double L = 0.0;
                for (std::size_t j = 1; j < n; ++j) L += seg[j];
                const double target = keep * L;
                double acc = 0.0;
                std::size_t j = 1;
                double u = 1.0;
                for (; j < n; ++j) {
                    const double sj = seg[j];
                    if (acc + sj >= target) {
                        u = sj > 0.0 ? (target - acc) / sj : 0.0;
                        break;
                    }
                    acc += sj;
                }
                if (j >= n) break;  // rounding: nothing to cut
                // The new tip lies u of the way along segment (j-1, j); every per-point
                // quantity of the tip is interpolated the same way.
                auto lerp = [u](const auto& x0, const auto& x1) { return x0 + u * (x1 - x0); };
                store3(v, Work::kPx, j, lerp(load3(v, Work::kPx, j - 1), load3(v, Work::kPx, j)));
                if (haveFrame) {
                    const Vec3 T = glm::normalize(
                        lerp(load3(v, Work::kTx, j - 1), load3(v, Work::kTx, j)));
                    const Vec3 nn = lerp(load3(v, Work::kNx, j - 1), load3(v, Work::kNx, j));
                    const Vec3 N = glm::normalize(nn - glm::dot(nn, T) * T);
                    store3(v, Work::kTx, j, T);
                    store3(v, Work::kNx, j, N);
                    store3(v, Work::kQx, j, glm::cross(T, N));
                }
                S[j] = lerp(S[j - 1], S[j]);
                t[j] = lerp(t[j - 1], t[j]);
                const double jIndex = j + 1 == n ? tipIndex : double(j);
                tipIndex = double(j - 1) + u * (jIndex - double(j - 1));
                dstW[j] = float(dstW[j - 1] + u * (dstW[j] - dstW[j - 1]));
                n = j + 1;
                break;
            }
            }
        }
        run.counts[i] = int64_t(n);
        pos += int64_t(n);
        for (std::size_t j = 0; j < n; ++j) {
            dst[3 * j] = float(px[j]);
            dst[3 * j + 1] = float(py[j]);
            dst[3 * j + 2] = float(pz[j]);
        }
    }
}

using ChunkFn = void (*)(const StyleRun&, std::size_t, std::size_t);

void styleChunkBaseline(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Scalar>(run, b0, e0);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(HAIRMESH_STYLE_NO_DISPATCH)
#define HAIRMESH_STYLE_DISPATCH 1
// The same code for wider vectors; no FMA (the results stay those of the baseline).
__attribute__((target("avx2"), flatten)) void styleChunkAvx2(const StyleRun& run, std::size_t b0,
                                                             std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Scalar>(run, b0, e0);
}
__attribute__((target("avx512f,avx512dq,avx512vl"), flatten)) void
styleChunkAvx512(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Lanes>(run, b0, e0);
}
#endif

// The widest instruction set this CPU has; HAIRMESH_SIMD=sse2 or avx2 caps it (for tests
// and comparisons: every choice gives the same bits).
ChunkFn pickChunkFn()
{
#ifdef HAIRMESH_STYLE_DISPATCH
    if (internal::simdAllowsAvx512()) return styleChunkAvx512;
    if (internal::simdAllowsAvx2()) return styleChunkAvx2;
#endif
    return styleChunkBaseline;
}

void validateOp(std::size_t i, const StyleOp& op)
{
    const int t = int(op.type);
    if (t < 0 || t > 7)
        throw Error(ErrorCode::InvalidArgument,
                    "style operation " + std::to_string(i) + ": unknown type " + std::to_string(t));
    const double big = 1e12;
    checkRange(i, op, "amount", op.amount, 0.0, big);
    checkRange(i, op, "radius", op.radius, 0.0, big);
    checkRange(i, op, "amplitude", op.amplitude, 0.0, big);
    checkRange(i, op, "frequency", op.frequency, 0.0, big);
    checkRange(i, op, "variation", op.variation, 0.0, 1.0);
    checkRange(i, op, "angle", op.angle, -big, big);
    checkRange(i, op, "angleVariation", op.angleVariation, 0.0, 360.0);
    checkRange(i, op, "octaves", op.octaves, 1, 16);
    checkRange(i, op, "lacunarity", op.lacunarity, 1e-3, 1e3);
    checkRange(i, op, "gain", op.gain, 0.0, 1.0);
    checkRange(i, op, "correlation", op.correlation, 0.0, 1.0);
    checkRange(i, op, "tightness", op.tightness, 0.0, 1.0);
    checkRange(i, op, "tipSpread", op.tipSpread, 0.0, 1.0);
    checkRange(i, op, "clumps", op.clumps, 0, 65536);
    checkRange(i, op, "fraction", op.fraction, 0.0, 1.0);
    checkRange(i, op, "turns", op.turns, -big, big);
    const Ramp& r = op.ramp;
    if (r.t.size() != r.v.size()) bad(i, op, "the ramp needs as many values as positions");
    for (std::size_t k = 0; k < r.t.size(); ++k) {
        if (!std::isfinite(r.t[k]) || r.t[k] < 0.0 || r.t[k] > 1.0)
            bad(i, op, "ramp positions must be in [0, 1]");
        if (!std::isfinite(r.v[k])) bad(i, op, "ramp values must be finite");
        if (k > 0 && r.t[k] < r.t[k - 1]) bad(i, op, "ramp positions must be ascending");
    }
    for (double v : op.mask.bundleValues)
        if (!std::isfinite(v) || v < 0.0 || v > 1.0)
            bad(i, op, "mask bundle values must be in [0, 1]");
}

}  // namespace

void validateStyle(const Style& style)
{
    for (std::size_t i = 0; i < style.operations.size(); ++i) validateOp(i, style.operations[i]);
}

namespace internal {

// Apply one style to the strands whose group is onlyGroup (all when < 0), transactionally.
void applyStyleImpl(Strands& st, const HairMesh& mesh, const Style& style, int32_t onlyGroup,
                    const ProgressFn& progress)
{
    const MeshData& m = internal::meshData(mesh);
    validateStyle(style);
    checkEmbedding(st, m, mesh.topologyHash(), false, "applyStyle");
    // Only the strands this pass styles need their synthesis layout (other groups may be cut).
    for (std::size_t i = 0; i < st.strandCount(); ++i)
        if (inGroup(st, i, onlyGroup) &&
            st.offsets[i + 1] - st.offsets[i] != layoutCount(st.synthesis, m.tip[st.bundleIds[i]]))
            throw Error(ErrorCode::InvalidOperation,
                        "applyStyle: strand " + std::to_string(i) +
                            " does not have the point count of its synthesis layout "
                            "(cut by a length operation?): resynthesize the strands before styling "
                            "them again");
    const std::size_t N = st.strandCount();
    const std::size_t B = m.bundleCount();
    if (N == 0 || style.operations.empty()) return;

    // Prepare every operation: seed, ramp, mask tables, centre curves.
    std::vector<Prepared> ops(style.operations.size());
    bool anyCut = false;
    for (std::size_t k = 0; k < ops.size(); ++k) {
        const StyleOp& op = style.operations[k];
        Prepared& p = ops[k];
        p.op = &op;
        p.seed = hash3(style.seed, kOpSeed + k, op.seed);
        p.ramp = op.ramp.empty() ? defaultRamp(op.type) : op.ramp;
        p.bundleWeight.assign(B, 1.0);
        if (!op.mask.bundles.empty()) {
            std::vector<double> in(B, 0.0);
            for (int32_t b : op.mask.bundles) {
                if (b < 0 || std::size_t(b) >= B)
                    bad(k, op,
                        "mask bundle " + std::to_string(b) + " is not a bundle of this mesh (" +
                            std::to_string(B) + " bundles)");
                in[std::size_t(b)] = 1.0;
            }
            for (std::size_t b = 0; b < B; ++b) p.bundleWeight[b] *= in[b];
        }
        if (!op.mask.rootFaces.empty()) {
            std::vector<double> in(B, 0.0);
            for (int32_t f : op.mask.rootFaces) {
                FaceRef r{-1, -1};
                if (f >= 0 && f < m.faceOffset.back()) r = mesh.face(f);
                if (r.layer != 0)
                    bad(k, op,
                        "mask root face " + std::to_string(f) + " is not a root face of this mesh");
                in[std::size_t(r.bundle)] = 1.0;
            }
            for (std::size_t b = 0; b < B; ++b) p.bundleWeight[b] *= in[b];
        }
        if (!op.mask.bundleValues.empty()) {
            if (op.mask.bundleValues.size() != B)
                bad(k, op,
                    "the mask has " + std::to_string(op.mask.bundleValues.size()) +
                        " bundle values for " + std::to_string(B) + " bundles");
            for (std::size_t b = 0; b < B; ++b) p.bundleWeight[b] *= op.mask.bundleValues[b];
        }
        p.groups = op.mask.groups;
        std::sort(p.groups.begin(), p.groups.end());
        p.invert = op.mask.invert;
        if (op.type == StyleOpType::Length) anyCut = true;
        if (op.type == StyleOpType::Clump || op.type == StyleOpType::Twist) {
            // Operations with the same leader count share the curves.
            for (std::size_t q = 0; q < k && !p.centres; ++q)
                if (ops[q].centres && ops[q].op->clumps == op.clumps &&
                    (op.clumps == 0 || ops[q].op->seed == op.seed))
                    p.centres = ops[q].centres;
            if (!p.centres)
                p.centres =
                    makeCentres(st, m, op.clumps, hash3(style.seed, kLeader, op.seed), onlyGroup);
        }
    }
    const FaceFrames ff = buildFaceFrames(m);
    bool needFrame = false;
    for (const Prepared& p : ops)
        needFrame =
            needFrame || p.op->type <= StyleOpType::Noise || p.op->type == StyleOpType::Strays;
    const BundleRefs refs = needFrame ? buildBundleRefs(ff, m, st.synthesis) : BundleRefs{};

    // Without a progress callback nothing can interrupt the loop below (every check is done),
    // so it styles in place; with one, into new arrays swapped in at the end, so a cancel
    // leaves the strands as they were.
    const bool inPlace = !progress;
    Buffer<float> outPoints, outWidths;
    if (!inPlace) {
        outPoints.resize(st.points.size());
        outWidths.resize(st.widths.size());
    }
    float* const outP = inPlace ? st.points.data() : outPoints.data();
    float* const outW = inPlace ? st.widths.data() : outWidths.data();
    std::vector<int64_t> counts(N);
    const StyleRun run{&st,      &m,   &ff,  &refs,         &ops, onlyGroup,
                       needFrame, inPlace, outP, outW, counts.data()};
    const ChunkFn chunkFn = pickChunkFn();
    std::mutex chunkMutex;
    std::vector<std::pair<std::size_t, std::size_t>> chunks;
    parallelChunks(N, 256, progress, 0.0, anyCut ? 0.9 : 1.0, [&](std::size_t b0, std::size_t e0) {
        chunkFn(run, b0, e0);
        if (inPlace) {
            std::lock_guard<std::mutex> lock(chunkMutex);
            chunks.emplace_back(b0, e0);
        }
    });

    bool cut = false;
    for (std::size_t i = 0; i < N && !cut; ++i)
        cut = counts[i] != st.offsets[i + 1] - st.offsets[i];
    if (!cut) {
        if (!inPlace) {
            st.points = std::move(outPoints);  // copied in when the arrays wrap caller memory
            st.widths = std::move(outWidths);
        }
        return;
    }
    Buffer<int64_t> offsets(N + 1, 0);
    for (std::size_t i = 0; i < N; ++i) offsets[i + 1] = offsets[i] + counts[i];
    if (inPlace) {
        // Slide the packed chunks down in order: each lands before the next one's data.
        std::sort(chunks.begin(), chunks.end());
        for (const auto& c : chunks) {
            const int64_t from = st.offsets[c.first], to = offsets[c.first],
                          len = offsets[c.second] - offsets[c.first];
            if (from != to) {
                std::memmove(st.points.data() + 3 * to, st.points.data() + 3 * from,
                             sizeof(float) * 3 * std::size_t(len));
                std::memmove(st.widths.data() + to, st.widths.data() + from,
                             sizeof(float) * std::size_t(len));
            }
        }
        st.points.resize(3 * std::size_t(offsets[N]));
        st.widths.resize(std::size_t(offsets[N]));
        st.offsets = std::move(offsets);
        return;
    }
    Buffer<float> points, widths;
    points.resize(3 * std::size_t(offsets[N]));
    widths.resize(static_cast<std::size_t>(offsets[N]));
    parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t i = b0; i < e0; ++i) {
            const int64_t so = st.offsets[i], d = offsets[i];
            std::copy(outP + 3 * so, outP + 3 * (so + counts[i]), points.data() + 3 * d);
            std::copy(outW + so, outW + so + counts[i], widths.data() + d);
        }
    });
    st.offsets = std::move(offsets);
    st.points = std::move(points);
    st.widths = std::move(widths);
    if (progress) progress(1.0);  // done: a cancel this late changes nothing
}

}  // namespace internal

void applyStyle(Strands& strands, const HairMesh& mesh, const Style& style,
                const ProgressFn& progress)
{
    internal::applyStyleImpl(strands, mesh, style, -1, progress);
    strands.tagChanged();
}

Strands growStyled(const HairMesh& mesh, const GrowOptions& options, const Style& style)
{
    validateStyle(style);
    ProgressFn growPart, stylePart;
    if (options.progress) {
        growPart = [&](double f) { return options.progress(0.5 * f); };
        stylePart = [&](double f) { return options.progress(0.5 + 0.5 * f); };
    }
    GrowOptions g = options;
    g.progress = growPart;
    Strands s = grow(mesh, g);
    applyStyle(s, mesh, style, stylePart);
    return s;
}

namespace {
void checkGroups(const std::vector<HairGroup>& groups)
{
    for (std::size_t k = 0; k < groups.size(); ++k) {
        const SynthesisOptions& a = groups[0].grow.synthesis;
        const SynthesisOptions& b = groups[k].grow.synthesis;
        if (a.spline != b.spline || a.samplesPerSegment != b.samplesPerSegment ||
            a.pointsPerStrand != b.pointsPerStrand || a.rootWidth != b.rootWidth ||
            a.tipWidth != b.tipWidth)
            throw Error(ErrorCode::InvalidArgument,
                        "hair group " + std::to_string(groups[k].id) +
                            ": all groups must use the same synthesis options");
        for (std::size_t q = 0; q < k; ++q)
            if (groups[q].id == groups[k].id)
                throw Error(ErrorCode::InvalidArgument,
                            "hair group id " + std::to_string(groups[k].id) + " is used twice");
        try {
            validateStyle(groups[k].style);
        } catch (const Error& e) {
            throw Error(e.code(), "hair group " + std::to_string(groups[k].id) + ": " + e.what());
        }
    }
}
}  // namespace

void applyGroupStyles(Strands& strands, const HairMesh& mesh, const std::vector<HairGroup>& groups,
                      const ProgressFn& progress)
{
    checkGroups(groups);
    internal::checkEmbedding(strands, internal::meshData(mesh), mesh.topologyHash(), true, "applyGroupStyles");
    // Each pass is transactional on its own; run them on a copy so a failure in a later
    // group leaves the caller's strands untouched.
    Strands work = strands;
    for (std::size_t k = 0; k < groups.size(); ++k) {
        ProgressFn sub;
        if (progress) {
            const double a = double(k) / groups.size(), b = double(k + 1) / groups.size();
            sub = [&, a, b](double f) { return progress(a + (b - a) * f); };
        }
        internal::applyStyleImpl(work, mesh, groups[k].style, groups[k].id, sub);
    }
    strands = std::move(work);
    strands.tagChanged();
}

Strands growGroups(const HairMesh& mesh, const std::vector<HairGroup>& groups,
                   const ProgressFn& progress)
{
    checkGroups(groups);
    Strands all;
    if (groups.empty()) return all;
    all.synthesis = groups[0].grow.synthesis;
    all.topologyHash = mesh.topologyHash();
    for (std::size_t k = 0; k < groups.size(); ++k) {
        GrowOptions g = groups[k].grow;
        if (progress) {
            const double a = 0.5 * k / groups.size(), b = 0.5 * (k + 1) / groups.size();
            g.progress = [&, a, b](double f) { return progress(a + (b - a) * f); };
        } else {
            g.progress = {};
        }
        Strands s = grow(mesh, g);
        const int64_t p0 = all.offsets.back(), w0 = all.weightOffsets.back();
        for (std::size_t i = 1; i < s.offsets.size(); ++i) all.offsets.push_back(s.offsets[i] + p0);
        for (std::size_t i = 1; i < s.weightOffsets.size(); ++i)
            all.weightOffsets.push_back(s.weightOffsets[i] + w0);
        all.points.insert(all.points.end(), s.points.begin(), s.points.end());
        all.widths.insert(all.widths.end(), s.widths.begin(), s.widths.end());
        all.bundleIds.insert(all.bundleIds.end(), s.bundleIds.begin(), s.bundleIds.end());
        all.groupIds.insert(all.groupIds.end(), s.bundleIds.size(), groups[k].id);
        all.weights.insert(all.weights.end(), s.weights.begin(), s.weights.end());
        all.rootPoints.insert(all.rootPoints.end(), s.rootPoints.begin(), s.rootPoints.end());
    }
    if (all.strandCount() == 0) return all;
    ProgressFn sub;
    if (progress) sub = [&](double f) { return progress(0.5 + 0.5 * f); };
    applyGroupStyles(all, mesh, groups, sub);
    return all;
}

Strands growWithDocument(const HairMesh& mesh, const StyleDocument& d, const GrowOptions& defaults)
{
    switch (d.kind) {
    case StyleDocument::Kind::Style:
        if (defaults.count <= 0 && !(defaults.density > 0.0))
            throw Error(ErrorCode::InvalidArgument,
                        "a style needs a strand count or density to grow");
        return growStyled(mesh, defaults, d.style);
    case StyleDocument::Kind::Groups: {
        std::vector<HairGroup> groups = d.groups;
        for (std::size_t k = 0; k < groups.size(); ++k) {
            groups[k].grow.synthesis = defaults.synthesis;
            if (k >= d.groupHasCount.size() || !d.groupHasCount[k]) {
                groups[k].grow.count = defaults.count;
                groups[k].grow.density = defaults.density;
            }
        }
        return growGroups(mesh, groups, defaults.progress);
    }
    case StyleDocument::Kind::Wisps: {
        WispOptions w = d.wisps;
        w.synthesis = defaults.synthesis;
        return generateWisps(mesh, w).strands;
    }
    case StyleDocument::Kind::Cylinders: {
        CylinderOptions c = d.cylinders;
        c.synthesis = defaults.synthesis;
        return generateCylinders(mesh, c).strands;
    }
    }
    throw Error(ErrorCode::InvalidArgument, "unknown style document kind");
}

}  // namespace hairmesh
