// SPDX-License-Identifier: Apache-2.0
// Wisps (Choe and Ko 2005) from the hair mesh (paper 3.4): wisp curves traced like strands,
// members placed in their mesh frame. Generalized cylinders: cylinders.cpp.
#include "style/op_table.hpp"
#include "style/option_table.hpp"
#include "style/radial.hpp"
#include "style/style_internal.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"

#include <hairmesh/mesh.hpp>
#include <hairmesh/threads.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {

namespace {

void checkWispOptions(const WispOptions& o)
{
    using namespace internal;
    const char* w = "wisps";
    for (const OptionRow<WispOptions>& row : kWispRows) {
        const std::string name = row.name;
        if (name == "exponent") continue;  // below, for Power only
        if (name == "tipRadius" && o.tipRadius < 0.0 && std::isfinite(o.tipRadius))
            continue;  // negative: the root radius
        checkOption(row, o, w);
    }
    if (uint64_t(o.wispCount) * uint64_t(o.strandsPerWisp) > (uint64_t(1) << 31))
        throw Error(ErrorCode::InvalidArgument, "wisps: more than 2^31 member strands");
    checkDistribution(o.distribution, w);
    if (o.distribution == RadialDistribution::Power)
        checkOption(*findOption(kWispRows, "exponent"), o, w);
    checkSynthesisOptions(o.synthesis);
    for (const StyleOp& op : o.wispStyle.operations)
        if (findOp(op.type) && (findOp(op.type)->flags & kCuts))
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
            const std::size_t n = strandPoints(P, curves, w);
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
                                    1.0 - o.lengthVariation * uniform01(o.seed, kMemberCut, i));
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
    // The members (points as float x, y, z and width; offsets, bundle, group and wisp ids) and
    // the wisp curves with their roots, before the curves are grown.
    const double points = internal::meanStrandPoints(internal::meshData(mesh), o.synthesis);
    const double members = double(o.wispCount) * double(o.strandsPerWisp);
    checkMemory(members * (16.0 * points + 8 + 4 + 4 + 4) +
                    double(o.wispCount) * (16.0 * points + 120),
                "wisps: " + std::to_string(o.wispCount) + " wisps of " +
                    std::to_string(o.strandsPerWisp) + " strands");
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

}  // namespace hairmesh
