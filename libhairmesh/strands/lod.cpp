// SPDX-License-Identifier: Apache-2.0
// Levels of detail (Unreal's groom LOD, Blender's child display percentage): nested strand
// subsets from a rank fixed at grow time, widths scaled to keep the covered fraction, points
// decimated to fewer samples a span (the layer points stay).
#include "strands/strands_internal.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {
namespace internal {

// Strand s is the root of stratum s of the area CDF (sampling.cpp), and strata run bundle by
// bundle: visiting them in bit-reversed index order takes every second stratum first, then
// every fourth between them, ..., so every prefix spreads over the root area by area (the
// first N / 2^k strands hold about each bundle's share). It needs no sort and no seed.
void bitReversedOrder(Buffer<int32_t>& order, std::size_t N)
{
    order.resize(N);
    int bits = 0;
    while ((std::size_t(1) << bits) < N) ++bits;
    std::size_t j = 0;
    for (uint64_t r = 0; r < (uint64_t(1) << bits); ++r) {
        uint64_t s = 0;
        for (int b = 0; b < bits; ++b) s |= ((r >> b) & 1) << (bits - 1 - b);
        if (s < N) order[j++] = int32_t(s);
    }
}

} // namespace internal

std::size_t lodStrandCount(std::size_t strandCount, int level, const LodOptions& options)
{
    if (level <= 0) return strandCount;
    const double n = std::ceil(double(strandCount) * std::pow(options.strandFraction, level));
    return std::min(strandCount, std::size_t(std::max(1.0, n)));
}

static void checkLod(const Strands& st, const HairMesh& mesh, int level, const LodOptions& o)
{
    internal::requireValid(st, "lodLevel");
    if (level < 0)
        internal::throwError(ErrorCode::InvalidArgument, "lodLevel: level ", level,
                             " is negative");
    if (!(o.strandFraction > 0.0 && o.strandFraction <= 1.0) ||
        !(o.pointFraction > 0.0 && o.pointFraction <= 1.0))
        throw Error(ErrorCode::InvalidArgument,
                    "lodLevel: the strand and point fractions must be in (0, 1]");
    if (!st.hasEmbedding() || st.topologyHash != mesh.topologyHash())
        throw Error(ErrorCode::InvalidArgument,
                    "lodLevel: the strands have no embedding on this mesh (grow them on it)");
    if (st.lodOrder.size() != st.strandCount())
        throw Error(ErrorCode::InvalidArgument,
                    "lodLevel: the strands have no LOD order (grow() gives them one)");
}

// Samples a span at level k: the level-0 count (samplesPerSegment, or in pointsPerStrand mode
// the points a span of the longest bundle gets) times pointFraction^k, at least 1, so every
// layer point remains a strand point.
static int32_t lodSamplesPerSegment(const Strands& st, const internal::MeshData& m, int level,
                                    double pointFraction)
{
    double s0 = st.synthesis.samplesPerSegment;
    if (st.synthesis.pointsPerStrand > 0) {
        int32_t maxTip = 1;
        for (int32_t t : m.tip) maxTip = std::max(maxTip, t);
        s0 = double(st.synthesis.pointsPerStrand - 1) / double(maxTip);
    }
    return std::max<int32_t>(1, int32_t(std::lround(s0 * std::pow(pointFraction, level))));
}

Strands lodLevel(const Strands& st, const HairMesh& mesh, int level, const LodOptions& options)
{
    checkLod(st, mesh, level, options);
    const internal::MeshData& m = internal::meshData(mesh);
    if (level == 0) return st;
    const std::size_t N = st.strandCount();
    const std::size_t K = lodStrandCount(N, level, options);
    // The kept strands in storage (bundle) order, and each one's place in that order.
    std::vector<int32_t> place(N, -1);
    for (std::size_t j = 0; j < K; ++j) place[std::size_t(st.lodOrder[j])] = 0;
    Strands out;
    out.bundleIds.reserve(K);
    out.groupIds.reserve(K);
    out.rootPoints.reserve(3 * K);
    out.weightOffsets.reserve(K + 1);
    for (std::size_t i = 0; i < N; ++i) {
        if (place[i] < 0) continue;
        place[i] = int32_t(out.bundleIds.size());
        out.bundleIds.push_back(st.bundleIds[i]);
        out.groupIds.push_back(st.groupIds.empty() ? 0 : st.groupIds[i]);
        out.rootPoints.insert(out.rootPoints.end(), st.rootPoints.begin() + 3 * i,
                              st.rootPoints.begin() + 3 * i + 3);
        out.weights.insert(out.weights.end(), st.weights.begin() + st.weightOffsets[i],
                           st.weights.begin() + st.weightOffsets[i + 1]);
        out.weightOffsets.push_back(int64_t(out.weights.size()));
    }
    out.lodOrder.resize(K);  // the same ranks: level k + 1 is a prefix of level k's order
    for (std::size_t j = 0; j < K; ++j) out.lodOrder[j] = place[std::size_t(st.lodOrder[j])];
    out.topologyHash = st.topologyHash;
    out.synthesis = st.synthesis;
    // Widths times N / K: the summed projected area (width x length) stays, and with it the
    // expected covered fraction 1 - exp(-sum w L / A) of strands that overlap at random.
    const float scale = float(double(N) / double(K));
    out.synthesis.rootWidth = st.synthesis.rootWidth * scale;
    out.synthesis.tipWidth = st.synthesis.tipWidth * scale;
    out.synthesis.samplesPerSegment = lodSamplesPerSegment(st, m, level, options.pointFraction);
    out.synthesis.pointsPerStrand = 0;
    internal::synthesize(out, m, {});
    return out;
}

} // namespace hairmesh
