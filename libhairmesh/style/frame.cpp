// The mesh-derived frame along strands, fractal noise, and shared checks.
#include "style/style_internal.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"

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
} // namespace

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
            for (int32_t i = 0; i < a; ++i) { c[i] = m.positions[f[i]]; cen += c[i]; }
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

void strandFrame(StrandFrame& f, const FaceFrames& ff, const MeshData& m, int32_t bundle,
                 const SynthesisOptions& o, const Vec3* P, std::size_t n)
{
    f.T.resize(n);
    f.N.resize(n);
    f.B.resize(n);
    f.s.resize(n);
    f.t.resize(n);
    if (n == 0) return;
    const int32_t tip = m.tip[bundle];
    const int32_t face0 = m.faceOffset[bundle];
    f.s[0] = 0.0;
    for (std::size_t j = 1; j < n; ++j) {
        Vec3 d = P[j] - P[j - 1];
        f.s[j] = f.s[j - 1] + std::sqrt(dot(d, d));
    }
    f.length = f.s[n - 1];
    const double inv = f.length > 0.0 ? 1.0 / f.length : 0.0;
    Vec3 prevN(0.0);
    for (std::size_t j = 0; j < n; ++j) {
        f.t[j] = f.length > 0.0 ? f.s[j] * inv : 0.0;
        const double g = layerParam(o, tip, int64_t(j), int64_t(n));
        int32_t k = std::min<int32_t>(std::max(0, tip - 1), int32_t(g));
        double u = tip > 0 ? g - k : 0.0;
        const std::size_t fa = std::size_t(face0 + k), fb = std::size_t(face0 + std::min(tip, k + 1));
        // Tangent: central differences, one-sided at the ends, the face normal when degenerate.
        Vec3 d = P[std::min(n - 1, j + 1)] - P[j > 0 ? j - 1 : 0];
        double dl = std::sqrt(dot(d, d));
        Vec3 T;
        if (dl > 1e-12 * (1.0 + f.length)) T = d / dl;
        else {
            T = (1.0 - u) * ff.normal[fa] + u * ff.normal[fb];
            double tl = std::sqrt(dot(T, T));
            T = tl > 0.0 ? T / tl : Vec3(0, 0, 1);
        }
        Vec3 R = (1.0 - u) * ff.ref[fa] + u * ff.ref[fb];
        Vec3 N = R - dot(R, T) * T;
        double nl = dot(N, N);
        if (nl < 1e-16) {
            // Reference along the tangent: carry the previous normal over.
            N = j > 0 ? prevN - dot(prevN, T) * T : Vec3(0.0);
            nl = dot(N, N);
            if (nl < 1e-16) { N = anyOrthogonal(T); nl = 1.0; }
        }
        N /= std::sqrt(nl);
        f.T[j] = T;
        f.N[j] = N;
        f.B[j] = cross(T, N);
        prevN = N;
    }
}

void addFractalNoise(double* out, const double* x, std::size_t n, uint64_t seed, uint64_t stream,
                     int32_t octaves, double lacunarity, double gain, double scale)
{
    double var = 0.0, g = 1.0;
    for (int32_t o = 0; o < octaves; ++o, g *= gain) var += g * g;
    const double norm = scale / std::sqrt(var * kValueNoiseVariance);
    double freq = 1.0, amp = 1.0;
    for (int32_t o = 0; o < octaves; ++o, freq *= lacunarity, amp *= gain) {
        const uint64_t st = stream * 64 + uint64_t(o);
        // A random offset per octave (and stream) decorrelates octaves and strands and makes
        // the position inside a lattice cell uniform.
        const double offset = 1024.0 + 1024.0 * uniform01(seed, st, ~uint64_t(0));
        int64_t cached = INT64_MIN;
        double l0 = 0.0, l1 = 0.0;
        const double a = amp * norm;
        for (std::size_t j = 0; j < n; ++j) {
            const double p = x[j] * freq + offset;
            const double fl = std::floor(p);
            const int64_t k = int64_t(fl);
            if (k != cached) {
                if (k == cached + 1) { l0 = l1; }
                else { l0 = 2.0 * uniform01(seed, st, uint64_t(k)) - 1.0; }
                l1 = 2.0 * uniform01(seed, st, uint64_t(k + 1)) - 1.0;
                cached = k;
            }
            const double u = p - fl;
            const double fade = u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
            out[j] += a * (l0 + fade * (l1 - l0));
        }
    }
}

void checkEmbedding(const Strands& s, const MeshData& m, uint64_t hash, bool layout, const char* what)
{
    const std::string w(what);
    if (!s.hasEmbedding())
        throw Error(ErrorCode::InvalidArgument, w + ": the strands have no embedding (grow or resynthesize them on this mesh)");
    if (s.topologyHash != hash)
        throw Error(ErrorCode::InvalidArgument, w + ": the strands were grown on a mesh of another topology");
    const std::size_t N = s.strandCount();
    if (s.bundleIds.size() != N || s.widths.size() != s.pointCount() || s.points.size() % 3 != 0 ||
        s.offsets.back() != int64_t(s.pointCount()) || (!s.groupIds.empty() && s.groupIds.size() != N) ||
        s.weightOffsets.back() != int64_t(s.weights.size()))
        throw Error(ErrorCode::InvalidArgument, w + ": the strands' arrays have inconsistent sizes");
    for (std::size_t i = 0; i < N; ++i) {
        const int32_t b = s.bundleIds[i];
        if (b < 0 || std::size_t(b) >= m.bundleCount() || s.weightOffsets[i + 1] - s.weightOffsets[i] != m.arity[b])
            throw Error(ErrorCode::InvalidArgument, w + ": strand " + std::to_string(i) + " does not belong to this mesh");
        const int64_t c = s.offsets[i + 1] - s.offsets[i];
        if (c < 0) throw Error(ErrorCode::InvalidArgument, w + ": the strands' offsets are not ascending");
        if (layout && c != layoutCount(s.synthesis, m.tip[b]))
            throw Error(ErrorCode::InvalidOperation,
                        w + ": strand " + std::to_string(i) + " does not have the point count of its synthesis layout "
                        "(cut by a length operation?): resynthesize the strands before styling them again");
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
        for (int32_t i = 0; i < m.arity[b]; ++i) c.weights[std::size_t(c.weightOffsets[b]) + i] = 1.0 / m.arity[b];
    c.groupIds.assign(B, 0);
    synthesize(c, m, {});
    return c;
}

} // namespace internal
} // namespace hairmesh
