// SPDX-License-Identifier: Apache-2.0
// Generalized cylinders (Kim and Neumann 2002) from the hair mesh: level 0 around bundle centre
// curves or grown curves, each further level's children in their parent's cross-section,
// strands inside the leaves.
#include "style/option_table.hpp"
#include "style/radial.hpp"
#include "style/style_internal.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>
#include <hairmesh/threads.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {

namespace {

void checkCylinderOptions(const CylinderOptions& o, const internal::MeshData& m)
{
    using namespace internal;
    const char* what = "cylinders";
    checkSynthesisOptions(o.synthesis);
    for (const OptionRow<CylinderOptions>& row : kCylinderRows)
        if (std::string(row.name) != "exponent") checkOption(row, o, what);
    checkDistribution(o.distribution, what);
    if (o.distribution == RadialDistribution::Power)
        checkOption(*findOption(kCylinderRows, "exponent"), o, what);
    if (o.levels.size() > kMaxCylinderLevels)
        internal::throwError(ErrorCode::InvalidArgument, "cylinders: at most ", kMaxCylinderLevels,
                             " levels below the first");
    for (const CylinderLevel& l : o.levels)
        for (const OptionRow<CylinderLevel>& row : kCylinderLevelRows) checkOption(row, l, what);
    for (const Vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument,
                        "cylinders: the mesh has non-finite vertex positions");
}

// The level-0 centre curves: with count 0 each bundle's centre curve (bundles with a tip layer),
// else curves grown like strands.
Strands levelZeroCurves(const HairMesh& mesh, const CylinderOptions& o)
{
    const internal::MeshData& m = internal::meshData(mesh);
    Strands base;
    if (o.count != 0) {
        GrowOptions g;
        g.count = o.count;
        g.seed = o.seed;
        g.synthesis = o.synthesis;
        return grow(mesh, g);
    }
    Strands all = internal::bundleCentres(m, o.synthesis);
    base.synthesis = o.synthesis;
    base.offsets.assign(1, 0);
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        if (m.tip[b] < 1) continue;
        base.offsets.push_back(base.offsets.back() + all.offsets[b + 1] - all.offsets[b]);
        base.points.insert(base.points.end(), all.points.begin() + 3 * all.offsets[b],
                           all.points.begin() + 3 * all.offsets[b + 1]);
        base.bundleIds.push_back(int32_t(b));
    }
    return base;
}

// Level-major numbering: level L's cylinders follow level L-1's; child c of parent p at index
// levelStart[L] + p_local * children + c.
struct Layout {
    std::vector<std::size_t> perLevel;    // cylinders per level
    std::vector<std::size_t> levelStart;  // first index per level, then the total
    std::size_t total() const { return levelStart.back(); }
    std::size_t leaves() const { return perLevel.back(); }
    std::size_t firstLeaf() const { return levelStart[perLevel.size() - 1]; }
};

Layout layoutOf(const CylinderOptions& o, std::size_t levelZero)
{
    Layout y;
    y.perLevel = {levelZero};
    for (const CylinderLevel& l : o.levels)
        y.perLevel.push_back(y.perLevel.back() * std::size_t(l.children));
    y.levelStart = {0};
    for (std::size_t c : y.perLevel) y.levelStart.push_back(y.levelStart.back() + c);
    if (y.total() > (std::size_t(1) << 26) ||
        y.leaves() * std::size_t(o.strandsPerLeaf) > (std::size_t(1) << 31))
        throw Error(ErrorCode::InvalidArgument, "cylinders: the hierarchy is too large");
    return y;
}

// Parents, levels, bundles and sample offsets of every cylinder (each has its level-0
// ancestor's sample count); the sample arrays sized.
void numberCylinders(CylinderHierarchy& h, const Layout& y, const CylinderOptions& o,
                     const Strands& base)
{
    const std::size_t total = y.total();
    h.parent.resize(total);
    h.level.resize(total);
    h.bundle.resize(total);
    h.sampleOffsets.assign(total + 1, 0);
    for (std::size_t L = 0; L < y.perLevel.size(); ++L)
        for (std::size_t q = 0; q < y.perLevel[L]; ++q) {
            const std::size_t c = y.levelStart[L] + q;
            std::size_t root = q;
            for (std::size_t d = L; d > 0; --d) root /= std::size_t(o.levels[d - 1].children);
            h.level[c] = int32_t(L);
            h.parent[c] =
                L == 0 ? -1
                       : int32_t(y.levelStart[L - 1] + q / std::size_t(o.levels[L - 1].children));
            h.bundle[c] = base.bundleIds[root];
            h.sampleOffsets[c + 1] =
                h.sampleOffsets[c] + base.offsets[root + 1] - base.offsets[root];
        }
    const std::size_t S = std::size_t(h.sampleOffsets[total]);
    h.centres.resize(S);
    h.normals.resize(S);
    h.binormals.resize(S);
    h.radii.resize(S);
}

// Level 0: the curves' points, their mesh frame, and radii from the bundle's face areas (count
// 0: the equal-area disk; else radius scaled by sqrt(area / root area)).
void sampleLevelZero(CylinderHierarchy& h, const Strands& base, const internal::MeshData& m,
                     const CylinderOptions& o)
{
    using namespace internal;
    const FaceFrames ff = buildFaceFrames(m);
    const bool perBundle = o.count == 0;
    parallelChunks(base.strandCount(), 16, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        std::vector<Vec3> P;
        StrandFrame F;
        for (std::size_t c = b0; c < e0; ++c) {
            const std::size_t n = strandPoints(P, base, c);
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
}

// Level L's cylinders in their parents' normalised cross-sections, in the parents' frames.
void placeChildren(CylinderHierarchy& h, const Layout& y, std::size_t L, const CylinderOptions& o)
{
    using namespace internal;
    const CylinderLevel& lv = o.levels[L - 1];
    parallelChunks(y.perLevel[L], 64, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t q = b0; q < e0; ++q) {
            const std::size_t c = y.levelStart[L] + q;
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

// strandsPerLeaf strands in every leaf, placed like wisp members; widths of the synthesis.
void fillLeaves(CylinderHierarchy& h, const Layout& y, const CylinderOptions& o,
                uint64_t topologyHash)
{
    using namespace internal;
    const std::size_t K = std::size_t(o.strandsPerLeaf);
    const std::size_t N = y.leaves() * K;
    const std::size_t leaf0 = y.firstLeaf();
    Strands& s = h.strands;
    s.synthesis = o.synthesis;
    s.topologyHash = topologyHash;
    s.offsets.assign(N + 1, 0);
    for (std::size_t l = 0; l < y.leaves(); ++l) {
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
}

}  // namespace

CylinderHierarchy generateCylinders(const HairMesh& mesh, const CylinderOptions& o)
{
    const internal::MeshData& m = internal::meshData(mesh);
    checkCylinderOptions(o, m);
    const Strands base = levelZeroCurves(mesh, o);
    const Layout layout = layoutOf(o, base.strandCount());
    // Every cylinder's samples (centre, normal, binormal, radius) and the leaves' strands
    // (points as float x, y, z and width; offsets, bundle, group and leaf ids), at the level-0
    // curves' mean sample count.
    const double samples =
        base.strandCount() ? double(base.pointCount()) / double(base.strandCount()) : 0.0;
    const double strands = double(layout.leaves()) * double(o.strandsPerLeaf);
    checkMemory(double(layout.total()) * (samples * (3 * 24 + 8) + 24) +
                    strands * (16.0 * samples + 8 + 4 + 4 + 4),
                "cylinders: " + std::to_string(layout.total()) + " cylinders, " +
                    std::to_string(uint64_t(strands)) + " strands");
    CylinderHierarchy h;
    numberCylinders(h, layout, o, base);
    sampleLevelZero(h, base, m, o);
    for (std::size_t L = 1; L < layout.perLevel.size(); ++L) placeChildren(h, layout, L, o);
    fillLeaves(h, layout, o, mesh.topologyHash());
    return h;
}

}  // namespace hairmesh
