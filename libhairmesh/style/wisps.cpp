// Wisps (Choe and Ko 2005) and generalized cylinders (Kim and Neumann 2002) from the hair mesh
// (paper 3.4): master curves traced like strands, members placed in their mesh frame.
#include "style/style_internal.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"

#include <hairmesh/mesh.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {

namespace {

enum Stream : uint64_t { kRho = 1, kPhi = 2, kWander = 3, kCut = 4, kChildRho = 5, kChildPhi = 6 };

void checkDistribution(RadialDistribution d, double exponent, const char* what)
{
    const int v = int(d);
    if (v < 0 || v > 2)
        throw Error(ErrorCode::InvalidArgument,
                    std::string(what) + ": unknown radial distribution " + std::to_string(v));
    if (d == RadialDistribution::Power &&
        (!std::isfinite(exponent) || exponent <= 0.0 || exponent > 100.0))
        throw Error(ErrorCode::InvalidArgument,
                    std::string(what) + ": the exponent must be in (0, 100]");
}

// Normalised distance from the centre (in [0, 1]) of a member, from a uniform u in [0, 1).
double radialSample(RadialDistribution d, double exponent, double u)
{
    switch (d) {
    case RadialDistribution::Uniform: return std::sqrt(u);
    case RadialDistribution::Gaussian:
        return std::min(1.0, 0.5 * std::sqrt(-2.0 * std::log1p(-u)));  // Rayleigh
    case RadialDistribution::Power: return std::pow(u, exponent);
    }
    return 0.0;
}

void checkFinite(double v, double lo, double hi, const char* what, const char* name)
{
    if (!std::isfinite(v) || v < lo || v > hi)
        throw Error(ErrorCode::InvalidArgument, std::string(what) + ": " + name + " must be in [" +
                                                    std::to_string(lo) + ", " + std::to_string(hi) +
                                                    "], not " + std::to_string(v));
}

void checkWispOptions(const WispOptions& o)
{
    const char* w = "wisps";
    if (o.wispCount < 0 || o.wispCount > (int64_t(1) << 31))
        throw Error(ErrorCode::InvalidArgument, "wisps: the wisp count must be in [0, 2^31]");
    if (o.strandsPerWisp < 0 || o.strandsPerWisp > 1000000)
        throw Error(ErrorCode::InvalidArgument, "wisps: strands per wisp must be in [0, 1000000]");
    if (uint64_t(o.wispCount) * uint64_t(o.strandsPerWisp) > (uint64_t(1) << 31))
        throw Error(ErrorCode::InvalidArgument, "wisps: more than 2^31 member strands");
    checkFinite(o.radius, 0.0, 1e12, w, "radius");
    if (o.tipRadius >= 0.0 || !std::isfinite(o.tipRadius))
        checkFinite(o.tipRadius, 0.0, 1e12, w, "tipRadius");
    checkFinite(o.variation, 0.0, 10.0, w, "variation");
    checkFinite(o.variationFrequency, 0.0, 1e12, w, "variationFrequency");
    checkFinite(o.lengthVariation, 0.0, 1.0, w, "lengthVariation");
    checkDistribution(o.distribution, o.exponent, w);
    internal::checkSynthesisOptions(o.synthesis);
    for (const StyleOp& op : o.wispStyle.operations)
        if (op.type == StyleOpType::Length)
            throw Error(ErrorCode::InvalidArgument,
                        "wisps: the wisp style must not cut (use lengthVariation for the members)");
    validateStyle(o.wispStyle);
}

// Drop the points past counts[i] of each strand (points were written at their full offsets).
void compact(Strands& s, const std::vector<int64_t>& counts)
{
    const std::size_t N = s.strandCount();
    Buffer<int64_t> off(N + 1, 0);
    for (std::size_t i = 0; i < N; ++i) off[i + 1] = off[i] + counts[i];
    if (off[N] == s.offsets[N]) return;
    Buffer<float> p, w;
    p.resize(3 * std::size_t(off[N]));
    w.resize(static_cast<std::size_t>(off[N]));
    internal::parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            std::copy(s.points.data() + 3 * s.offsets[i],
                      s.points.data() + 3 * (s.offsets[i] + counts[i]), p.data() + 3 * off[i]);
            std::copy(s.widths.data() + s.offsets[i], s.widths.data() + s.offsets[i] + counts[i],
                      w.data() + off[i]);
        }
    });
    s.offsets.swap(off);
    s.points.swap(p);
    s.widths.swap(w);
}

// Cut a polyline to keep * its length; returns the new count (>= 2) and moves the tip.
std::size_t cutPolyline(Vec3* P, float* W, std::size_t n, double keep)
{
    if (keep >= 1.0 || n < 2) return n;
    double L = 0.0;
    for (std::size_t j = 1; j < n; ++j) L += glm::length(P[j] - P[j - 1]);
    const double target = keep * L;
    double acc = 0.0;
    for (std::size_t j = 1; j < n; ++j) {
        const double seg = glm::length(P[j] - P[j - 1]);
        if (acc + seg >= target) {
            const double u = seg > 0.0 ? (target - acc) / seg : 0.0;
            P[j] = P[j - 1] + u * (P[j] - P[j - 1]);
            W[j] = float(W[j - 1] + u * (W[j] - W[j - 1]));
            return j + 1;
        }
        acc += seg;
    }
    return n;
}

}  // namespace

Strands populateWisps(const Strands& curves, const HairMesh& mesh, const WispOptions& o,
                      std::vector<int32_t>* wispOfStrand)
{
    using namespace internal;
    checkWispOptions(o);
    const MeshData& m = internal::meshData(mesh);
    checkEmbedding(curves, m, mesh.topologyHash(), true, "populateWisps");
    const std::size_t W = curves.strandCount();
    const std::size_t K = std::size_t(o.strandsPerWisp);
    const std::size_t N = W * K;
    Strands s;
    s.synthesis = curves.synthesis;
    s.topologyHash = curves.topologyHash;
    s.offsets.assign(N + 1, 0);
    for (std::size_t w = 0; w < W; ++w) {
        const int64_t c = curves.offsets[w + 1] - curves.offsets[w];
        for (std::size_t k = 0; k < K; ++k) s.offsets[w * K + k + 1] = s.offsets[w * K + k] + c;
    }
    s.points.resize(3 * std::size_t(s.offsets[N]));
    s.widths.resize(std::size_t(s.offsets[N]));
    s.bundleIds.resize(N);
    s.groupIds.assign(N, 0);
    std::vector<int64_t> counts(N);
    const double tipR = o.tipRadius >= 0.0 ? o.tipRadius : o.radius;
    const FaceFrames ff = buildFaceFrames(m);
    parallelChunks(W, 16, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        std::vector<Vec3> P, Q;
        std::vector<double> nx, ny, X;
        StrandFrame F;
        for (std::size_t w = b0; w < e0; ++w) {
            const std::size_t n = std::size_t(curves.offsets[w + 1] - curves.offsets[w]);
            const float* src = curves.points.data() + 3 * curves.offsets[w];
            P.resize(n);
            for (std::size_t j = 0; j < n; ++j)
                P[j] = Vec3(src[3 * j], src[3 * j + 1], src[3 * j + 2]);
            strandFrame(F, ff, m, curves.bundleIds[w], curves.synthesis, P.data(), n);
            for (std::size_t k = 0; k < K; ++k) {
                const std::size_t i = w * K + k;
                const double rho =
                    radialSample(o.distribution, o.exponent, uniform01(o.seed, kRho, i));
                const double phi = kTwoPi * uniform01(o.seed, kPhi, i);
                const double cp = std::cos(phi) * rho, sp = std::sin(phi) * rho;
                nx.assign(n, 0.0);
                ny.assign(n, 0.0);
                if (o.variation > 0.0) {
                    X.resize(n);
                    for (std::size_t j = 0; j < n; ++j) X[j] = F.s[j] * o.variationFrequency;
                    const uint64_t ss = hash3(o.seed, kWander, i);
                    addFractalNoise(nx.data(), ny.data(), X.data(), n, ss, 0, 2, 2.0, 0.5,
                                    o.variation);
                }
                Q.resize(n);
                float* wid = s.widths.data() + s.offsets[i];
                std::copy(curves.widths.data() + curves.offsets[w],
                          curves.widths.data() + curves.offsets[w + 1], wid);
                for (std::size_t j = 0; j < n; ++j) {
                    const double R = o.radius + (tipR - o.radius) * F.t[j];
                    Q[j] = P[j] + R * ((cp + nx[j]) * F.N[j] + (sp + ny[j]) * F.B[j]);
                }
                std::size_t c = n;
                if (o.lengthVariation > 0.0)
                    c = cutPolyline(Q.data(), wid, n,
                                    1.0 - o.lengthVariation * uniform01(o.seed, kCut, i));
                counts[i] = int64_t(c);
                float* dst = s.points.data() + 3 * s.offsets[i];
                for (std::size_t j = 0; j < c; ++j) {
                    dst[3 * j] = float(Q[j].x);
                    dst[3 * j + 1] = float(Q[j].y);
                    dst[3 * j + 2] = float(Q[j].z);
                }
                s.bundleIds[i] = curves.bundleIds[w];
            }
        }
    });
    compact(s, counts);
    if (wispOfStrand) {
        wispOfStrand->resize(N);
        for (std::size_t i = 0; i < N; ++i)
            (*wispOfStrand)[i] = int32_t(i / std::max<std::size_t>(1, K));
    }
    return s;
}

Wisps generateWisps(const HairMesh& mesh, const WispOptions& o)
{
    checkWispOptions(o);
    Wisps w;
    GrowOptions g;
    g.count = o.wispCount;
    g.seed = o.seed;
    g.synthesis = o.synthesis;
    w.curves = grow(mesh, g);
    applyStyle(w.curves, mesh, o.wispStyle);
    w.strands = populateWisps(w.curves, mesh, o, &w.wispOfStrand);
    return w;
}

CylinderHierarchy generateCylinders(const HairMesh& mesh, const CylinderOptions& o)
{
    using namespace internal;
    const char* what = "cylinders";
    const MeshData& m = internal::meshData(mesh);
    checkSynthesisOptions(o.synthesis);
    if (o.count < 0 || o.count > (int64_t(1) << 24))
        throw Error(ErrorCode::InvalidArgument, "cylinders: the count must be in [0, 2^24]");
    checkFinite(o.radius, 0.0, 1e12, what, "radius");
    if (o.strandsPerLeaf < 0 || o.strandsPerLeaf > 1000000)
        throw Error(ErrorCode::InvalidArgument,
                    "cylinders: strands per leaf must be in [0, 1000000]");
    checkDistribution(o.distribution, o.exponent, what);
    if (o.levels.size() > 8)
        throw Error(ErrorCode::InvalidArgument, "cylinders: at most 8 levels below the first");
    for (const CylinderLevel& l : o.levels) {
        if (l.children < 1 || l.children > 1024)
            throw Error(ErrorCode::InvalidArgument, "cylinders: children must be in [1, 1024]");
        checkFinite(l.radiusScale, 0.0, 1.0, what, "radiusScale");
        checkFinite(l.spread, 0.0, 1.0, what, "spread");
    }
    for (const Vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument,
                        "cylinders: the mesh has non-finite vertex positions");

    // Level 0 from the mesh.
    Strands base;
    bool perBundle = o.count == 0;
    if (perBundle) {
        Strands all = bundleCentres(m, o.synthesis);
        std::vector<std::size_t> keep;
        for (std::size_t b = 0; b < m.bundleCount(); ++b)
            if (m.tip[b] >= 1) keep.push_back(b);
        base.synthesis = o.synthesis;
        base.offsets.assign(1, 0);
        for (std::size_t b : keep) {
            base.offsets.push_back(base.offsets.back() + all.offsets[b + 1] - all.offsets[b]);
            base.points.insert(base.points.end(), all.points.begin() + 3 * all.offsets[b],
                               all.points.begin() + 3 * all.offsets[b + 1]);
            base.bundleIds.push_back(int32_t(b));
        }
    } else {
        GrowOptions g;
        g.count = o.count;
        g.seed = o.seed;
        g.synthesis = o.synthesis;
        base = grow(mesh, g);
    }
    const FaceFrames ff = buildFaceFrames(m);
    CylinderHierarchy h;
    const std::size_t C0 = base.strandCount();
    // Cylinders per level and in all.
    std::vector<std::size_t> perLevel{C0};
    for (const CylinderLevel& l : o.levels)
        perLevel.push_back(perLevel.back() * std::size_t(l.children));
    std::size_t total = 0;
    for (std::size_t c : perLevel) total += c;
    const std::size_t leaves = perLevel.back();
    if (total > (std::size_t(1) << 26) ||
        leaves * std::size_t(o.strandsPerLeaf) > (std::size_t(1) << 31))
        throw Error(ErrorCode::InvalidArgument, "cylinders: the hierarchy is too large");
    // Level-major numbering: level L's cylinders follow level L-1's; child c of parent p at
    // index levelStart + p_local * children + c.
    std::vector<std::size_t> levelStart{0};
    for (std::size_t c : perLevel) levelStart.push_back(levelStart.back() + c);
    h.parent.resize(total);
    h.level.resize(total);
    h.bundle.resize(total);
    h.sampleOffsets.assign(total + 1, 0);
    std::vector<int64_t> samples0(C0);
    for (std::size_t c = 0; c < C0; ++c) samples0[c] = base.offsets[c + 1] - base.offsets[c];
    for (std::size_t L = 0; L < perLevel.size(); ++L)
        for (std::size_t q = 0; q < perLevel[L]; ++q) {
            const std::size_t c = levelStart[L] + q;
            std::size_t root = q;
            for (std::size_t d = L; d > 0; --d) root /= std::size_t(o.levels[d - 1].children);
            h.level[c] = int32_t(L);
            h.parent[c] =
                L == 0 ? -1
                       : int32_t(levelStart[L - 1] + q / std::size_t(o.levels[L - 1].children));
            h.bundle[c] = base.bundleIds[root];
            h.sampleOffsets[c + 1] = h.sampleOffsets[c] + samples0[root];
        }
    const std::size_t S = std::size_t(h.sampleOffsets[total]);
    h.centres.resize(S);
    h.normals.resize(S);
    h.binormals.resize(S);
    h.radii.resize(S);
    parallelChunks(C0, 16, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        std::vector<Vec3> P;
        StrandFrame F;
        for (std::size_t c = b0; c < e0; ++c) {
            const std::size_t n = std::size_t(samples0[c]);
            const float* src = base.points.data() + 3 * base.offsets[c];
            P.resize(n);
            for (std::size_t j = 0; j < n; ++j)
                P[j] = Vec3(src[3 * j], src[3 * j + 1], src[3 * j + 2]);
            const int32_t b = base.bundleIds[c];
            strandFrame(F, ff, m, b, o.synthesis, P.data(), n);
            const std::size_t at = std::size_t(h.sampleOffsets[c]);
            const double a0 = ff.area[std::size_t(m.faceOffset[b])];
            for (std::size_t j = 0; j < n; ++j) {
                const double g = layerParam(o.synthesis, m.tip[b], int64_t(j), int64_t(n));
                const int32_t k = std::min<int32_t>(std::max(0, m.tip[b] - 1), int32_t(g));
                const double u = m.tip[b] > 0 ? g - k : 0.0;
                const double area =
                    (1.0 - u) * ff.area[std::size_t(m.faceOffset[b] + k)] +
                    u * ff.area[std::size_t(m.faceOffset[b] + std::min(m.tip[b], k + 1))];
                h.centres[at + j] = P[j];
                h.normals[at + j] = F.N[j];
                h.binormals[at + j] = F.B[j];
                h.radii[at + j] =
                    perBundle
                        ? std::sqrt(std::max(0.0, area) / (0.5 * kTwoPi))
                        : (a0 > 0.0 ? o.radius * std::sqrt(std::max(0.0, area) / a0) : o.radius);
            }
        }
    });
    // Further levels: children in the parent's normalised cross-section.
    for (std::size_t L = 1; L < perLevel.size(); ++L) {
        const CylinderLevel& lv = o.levels[L - 1];
        parallelChunks(perLevel[L], 64, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
            for (std::size_t q = b0; q < e0; ++q) {
                const std::size_t c = levelStart[L] + q;
                const std::size_t p = std::size_t(h.parent[c]);
                const double rho = lv.spread * std::sqrt(uniform01(o.seed, kChildRho + 16 * L, c));
                const double phi = kTwoPi * uniform01(o.seed, kChildPhi + 16 * L, c);
                const double cp = rho * std::cos(phi), sp = rho * std::sin(phi);
                const std::size_t n = std::size_t(h.sampleOffsets[c + 1] - h.sampleOffsets[c]);
                const std::size_t at = std::size_t(h.sampleOffsets[c]),
                                  pa = std::size_t(h.sampleOffsets[p]);
                for (std::size_t j = 0; j < n; ++j) {
                    const double R = h.radii[pa + j];
                    h.centres[at + j] =
                        h.centres[pa + j] + R * (cp * h.normals[pa + j] + sp * h.binormals[pa + j]);
                    h.normals[at + j] = h.normals[pa + j];
                    h.binormals[at + j] = h.binormals[pa + j];
                    h.radii[at + j] = R * lv.radiusScale;
                }
            }
        });
    }
    // Strands inside the leaves.
    const std::size_t K = std::size_t(o.strandsPerLeaf);
    const std::size_t N = leaves * K;
    Strands& s = h.strands;
    s.synthesis = o.synthesis;
    s.topologyHash = mesh.topologyHash();
    s.offsets.assign(N + 1, 0);
    const std::size_t leaf0 = levelStart[perLevel.size() - 1];
    for (std::size_t l = 0; l < leaves; ++l) {
        const int64_t n = h.sampleOffsets[leaf0 + l + 1] - h.sampleOffsets[leaf0 + l];
        for (std::size_t k = 0; k < K; ++k) s.offsets[l * K + k + 1] = s.offsets[l * K + k] + n;
    }
    s.points.resize(3 * std::size_t(s.offsets[N]));
    s.widths.resize(std::size_t(s.offsets[N]));
    s.bundleIds.resize(N);
    s.groupIds.assign(N, 0);
    h.leafOfStrand.resize(N);
    const float w0 = o.synthesis.rootWidth, w1 = o.synthesis.tipWidth;
    parallelChunks(N, 256, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t i = b0; i < e0; ++i) {
            const std::size_t c = leaf0 + i / K;
            const double rho = radialSample(o.distribution, o.exponent, uniform01(o.seed, kRho, i));
            const double phi = kTwoPi * uniform01(o.seed, kPhi, i);
            const double cp = rho * std::cos(phi), sp = rho * std::sin(phi);
            const std::size_t at = std::size_t(h.sampleOffsets[c]);
            const std::size_t n = std::size_t(h.sampleOffsets[c + 1] - h.sampleOffsets[c]);
            float* dst = s.points.data() + 3 * s.offsets[i];
            float* wid = s.widths.data() + s.offsets[i];
            for (std::size_t j = 0; j < n; ++j) {
                const Vec3 p = h.centres[at + j] + h.radii[at + j] * (cp * h.normals[at + j] +
                                                                      sp * h.binormals[at + j]);
                dst[3 * j] = float(p.x);
                dst[3 * j + 1] = float(p.y);
                dst[3 * j + 2] = float(p.z);
                wid[j] = n > 1 ? w0 + (w1 - w0) * float(j) / float(n - 1) : w0;
            }
            s.bundleIds[i] = h.bundle[c];
            h.leafOfStrand[i] = int32_t(c);
        }
    });
    return h;
}

}  // namespace hairmesh
