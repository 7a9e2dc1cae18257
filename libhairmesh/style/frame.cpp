// SPDX-License-Identifier: Apache-2.0
// The mesh-derived frame along strands, fractal noise, and shared checks.
#include "style/style_internal.hpp"
#include "style/kernels.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"
#include "util/error.hpp"

#include <hairmesh/geometry.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {
namespace internal {

namespace {
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b)
{
    return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
// Any unit vector orthogonal to unit t, continuous in t away from the switch.
inline Vec3 anyOrthogonal(const Vec3& t)
{
    Vec3 a = std::abs(t.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    Vec3 n = a - dot(a, t) * t;
    return n / std::sqrt(dot(n, n));
}
}  // namespace

FaceFrames buildFaceFrames(const MeshData& m)
{
    FaceFrames ff;
    const std::size_t F = m.faceOffset.empty() ? 0 : std::size_t(m.faceOffset.back());
    ff.ref.assign(F, Vec3(0.0));
    ff.centroid.assign(F, Vec3(0.0));
    ff.normal.assign(F, Vec3(0.0));
    ff.area.assign(F, 0.0);
    std::vector<Vec3> c;
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        const int32_t a = m.arity[b];
        c.resize(std::size_t(a));
        for (int32_t k = 0; k <= m.tip[b]; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            Vec3 cen(0.0);
            for (int32_t i = 0; i < a; ++i) {
                c[i] = m.positions[f[i]];
                cen += c[i];
            }
            cen /= double(a);
            const std::size_t id = std::size_t(m.faceOffset[b] + k);
            ff.centroid[id] = cen;
            Vec3 r = 0.5 * (c[0] + c[1]) - cen;
            double len = std::sqrt(dot(r, r));
            ff.ref[id] = len > 0.0 ? r / len : Vec3(0.0);
            PolygonPlane pl = polygonPlane(c.data(), c.size());
            ff.normal[id] = pl.normal;
            ff.area[id] = polygonArea(c.data(), c.size());
        }
    }
    return ff;
}

void strandArcLength(StrandFrame& f, const Vec3* P, std::size_t n)
{
    f.s.resize(n);
    f.t.resize(n);
    if (n == 0) {
        f.length = 0.0;
        return;
    }
    f.s[0] = 0.0;
    for (std::size_t j = 1; j < n; ++j) {
        Vec3 d = P[j] - P[j - 1];
        f.s[j] = f.s[j - 1] + std::sqrt(dot(d, d));
    }
    f.length = f.s[n - 1];
    const double inv = f.length > 0.0 ? 1.0 / f.length : 0.0;
    for (std::size_t j = 0; j < n; ++j) f.t[j] = f.s[j] * inv;
}

void strandFrame(StrandFrame& f, const FaceFrames& ff, const MeshData& m, int32_t bundle,
                 const SynthesisOptions& o, const Vec3* P, std::size_t n)
{
    strandArcLength(f, P, n);
    strandFrameVectors(f, ff, m, bundle, o, P, n);
}

namespace {
// Where point j of n of a bundle's layout lies between its layers: faces fa, fb and the
// parameter u between them (layerParam without a division per point).
struct LayoutPoint {
    std::size_t fa, fb;
    double u;
};
struct BundleLayout {
    int32_t tip, face0;
    double gStep;
    bool fixedCount;
    BundleLayout(const MeshData& m, int32_t bundle, const SynthesisOptions& o, std::size_t n)
        : tip(m.tip[bundle]), face0(m.faceOffset[bundle]),
          gStep(o.pointsPerStrand > 0 ? (n > 1 ? double(tip) / double(n - 1) : 0.0)
                                      : 1.0 / double(std::max(1, o.samplesPerSegment))),
          fixedCount(o.pointsPerStrand > 0)
    {
    }
    LayoutPoint at(std::size_t j, std::size_t n) const
    {
        const double g = j + 1 == n && fixedCount ? double(tip) : double(j) * gStep;
        const int32_t k = std::min<int32_t>(std::max(0, tip - 1), int32_t(g));
        return {std::size_t(face0 + k), std::size_t(face0 + std::min(tip, k + 1)),
                tip > 0 ? g - k : 0.0};
    }
};
}  // namespace

BundleRefs buildBundleRefs(const FaceFrames& ff, const MeshData& m, const SynthesisOptions& o)
{
    BundleRefs r;
    const std::size_t B = m.bundleCount();
    r.offset.assign(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) r.offset[b + 1] = r.offset[b] + layoutCount(o, m.tip[b]);
    const std::size_t total = std::size_t(r.offset[B]);
    r.x.resize(total);
    r.y.resize(total);
    r.z.resize(total);
    for (std::size_t b = 0; b < B; ++b) {
        const std::size_t n = std::size_t(r.offset[b + 1] - r.offset[b]);
        const BundleLayout lay(m, int32_t(b), o, n);
        for (std::size_t j = 0; j < n; ++j) {
            const LayoutPoint q = lay.at(j, n);
            const Vec3 R = (1.0 - q.u) * ff.ref[q.fa] + q.u * ff.ref[q.fb];
            const std::size_t at = std::size_t(r.offset[b]) + j;
            r.x[at] = R.x;
            r.y[at] = R.y;
            r.z[at] = R.z;
        }
    }
    return r;
}

void strandFrameVectors(StrandFrame& f, const FaceFrames& ff, const MeshData& m, int32_t bundle,
                        const SynthesisOptions& o, const Vec3* P, std::size_t n)
{
    f.T.resize(n);
    f.N.resize(n);
    f.B.resize(n);
    if (n == 0) return;
    const double eps = 1e-12 * (1.0 + f.length);
    Vec3 prevN(0.0);
    const BundleLayout lay(m, bundle, o, n);
    for (std::size_t j = 0; j < n; ++j) {
        const LayoutPoint q = lay.at(j, n);
        const double u = q.u;
        const std::size_t fa = q.fa, fb = q.fb;
        // Tangent: central differences, one-sided at the ends, the face normal when degenerate.
        const Vec3 d = P[std::min(n - 1, j + 1)] - P[j > 0 ? j - 1 : 0];
        const double dl2 = dot(d, d);
        Vec3 T;
        if (dl2 > eps * eps)
            T = d * (1.0 / std::sqrt(dl2));
        else {
            T = (1.0 - u) * ff.normal[fa] + u * ff.normal[fb];
            const double tl = std::sqrt(dot(T, T));
            T = tl > 0.0 ? T / tl : Vec3(0, 0, 1);
        }
        const Vec3 R = (1.0 - u) * ff.ref[fa] + u * ff.ref[fb];
        Vec3 N = R - dot(R, T) * T;
        double nl = dot(N, N);
        if (nl < 1e-16) {
            // Reference along the tangent: carry the previous normal over.
            N = j > 0 ? prevN - dot(prevN, T) * T : Vec3(0.0);
            nl = dot(N, N);
            if (nl < 1e-16) {
                N = anyOrthogonal(T);
                nl = 1.0;
            }
        }
        N *= 1.0 / std::sqrt(nl);
        f.T[j] = T;
        f.N[j] = N;
        f.B[j] = cross(T, N);
        prevN = N;
    }
}

void addFractalNoise(double* outA, double* outB, const double* x, std::size_t n, uint64_t seed,
                     uint64_t stream, int32_t octaves, double lacunarity, double gain, double scale)
{
    if (outB)
        kernels::fractalNoise<true>(outA, outB, x, n, seed, stream, octaves, lacunarity, gain,
                                    scale);
    else
        kernels::fractalNoise<false>(outA, nullptr, x, n, seed, stream, octaves, lacunarity, gain,
                                     scale);
}

void evaluateRamp(const Ramp& r, const double* t, std::size_t n, double scale, double* out)
{
    if (r.t.size() <= 1) {
        const double v = scale * (r.t.empty() ? 1.0 : r.v[0]);
        for (std::size_t j = 0; j < n; ++j) out[j] = v;
        return;
    }
    // Locals: out may alias nothing here, but the compiler cannot know that of r's vectors.
    const double* rt = r.t.data();
    const double* rv = r.v.data();
    const std::size_t last = r.t.size() - 1;
    const double tFirst = rt[0], tLast = rt[last], vFirst = scale * rv[0], vLast = scale * rv[last];
    auto slopeOf = [&](std::size_t q) {
        return rt[q + 1] > rt[q] ? (rv[q + 1] - rv[q]) / (rt[q + 1] - rt[q]) : 0.0;
    };
    std::size_t k = 0;  // segment [rt[k], rt[k+1]]
    double slope = slopeOf(0), t0 = rt[0], t1 = rt[1], v0 = rv[0];
    for (std::size_t j = 0; j < n; ++j) {
        const double x = t[j];
        if (x <= tFirst) {
            out[j] = vFirst;
            continue;
        }
        if (x >= tLast) {
            out[j] = vLast;
            continue;
        }
        if (x >= t1) {
            while (k + 1 < last && x >= rt[k + 1]) ++k;
            slope = slopeOf(k);
            t0 = rt[k];
            t1 = rt[k + 1];
            v0 = rv[k];
        }
        out[j] = scale * (v0 + (x - t0) * slope);
    }
}

void checkEmbedding(const Strands& s, const MeshData& m, uint64_t hash, bool layout,
                    const char* what)
{
    const std::string w(what);
    requireValid(s, what);
    if (!s.hasEmbedding())
        throw Error(ErrorCode::InvalidArgument,
                    w + ": the strands have no embedding (grow or resynthesize them on this mesh)");
    if (s.topologyHash != hash)
        throw Error(ErrorCode::InvalidArgument,
                    w + ": the strands were grown on a mesh of another topology");
    const std::size_t N = s.strandCount();
    if (s.bundleIds.size() != N || s.widths.size() != s.pointCount() || s.points.size() % 3 != 0 ||
        s.offsets.back() != int64_t(s.pointCount()) ||
        (!s.groupIds.empty() && s.groupIds.size() != N) ||
        s.weightOffsets.back() != int64_t(s.weights.size()))
        throw Error(ErrorCode::InvalidArgument,
                    w + ": the strands' arrays have inconsistent sizes");
    for (std::size_t i = 0; i < N; ++i) {
        const int32_t b = s.bundleIds[i];
        if (b < 0 || std::size_t(b) >= m.bundleCount() ||
            s.weightOffsets[i + 1] - s.weightOffsets[i] != m.arity[b])
            internal::throwError(ErrorCode::InvalidArgument, w, ": strand ", i,
                                 " does not belong to this mesh");
        const int64_t c = s.offsets[i + 1] - s.offsets[i];
        if (c < 0)
            throw Error(ErrorCode::InvalidArgument, w + ": the strands' offsets are not ascending");
        if (layout && c != layoutCount(s.synthesis, m.tip[b]))
            internal::throwError(
                ErrorCode::InvalidOperation, w, ": strand ", i,
                " does not have the point count of its synthesis layout "
                "(cut by a length operation?): resynthesize the strands before styling "
                "them again");
    }
}

Strands bundleCentres(const MeshData& m, const SynthesisOptions& o)
{
    Strands c;
    c.synthesis = o;
    const std::size_t B = m.bundleCount();
    c.bundleIds.resize(B);
    c.weightOffsets.assign(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) {
        c.bundleIds[b] = int32_t(b);
        c.weightOffsets[b + 1] = c.weightOffsets[b] + m.arity[b];
    }
    c.weights.resize(std::size_t(c.weightOffsets[B]));
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t i = 0; i < m.arity[b]; ++i)
            c.weights[std::size_t(c.weightOffsets[b]) + i] = 1.0 / m.arity[b];
    c.groupIds.assign(B, 0);
    synthesize(c, m, {});
    return c;
}

}  // namespace internal
}  // namespace hairmesh
