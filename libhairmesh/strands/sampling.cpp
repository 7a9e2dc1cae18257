// SPDX-License-Identifier: Apache-2.0
// Root sampling and grow(): roots spread over the root faces by area, uniform inside each
// (ear-clipped) polygon, optionally Poisson-disk spaced; mean value coordinates in the face.
#include "strands/strands_internal.hpp"
#include "util/memory.hpp"
#include "util/random.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>
#include <hairmesh/threads.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace hairmesh {
namespace internal {
namespace {

// Random streams: one per use, so changing one sampler never shifts another.
enum Stream : uint64_t { kStratum = 1, kTriangle = 2, kBary1 = 3, kBary2 = 4, kShuffle = 5 };

struct FaceSampler {
    std::vector<int32_t> bundles;        // eligible bundles (tip >= 1, positive area)
    std::vector<double> cdf;             // cumulative area over bundles, normalised to 1
    std::vector<int64_t> triOffset;      // per eligible bundle, into tris / triCdf
    std::vector<int32_t> tris;           // local corner triples
    std::vector<double> triCdf;          // cumulative area within the bundle, normalised
    std::vector<PolygonPlane> planes;    // per bundle (all bundles): the best-fit plane
    std::vector<int64_t> cornerOffset;   // per bundle + 1, into corners2
    std::vector<Vec2> corners2;          // root corners projected on the plane
    double totalArea = 0.0;

    void build(const MeshData& m)
    {
        std::vector<Vec3> c;
        std::vector<Vec2> p;
        std::vector<int32_t> t;
        triOffset.push_back(0);
        planes.resize(m.arity.size());
        cornerOffset.assign(m.arity.size() + 1, 0);
        for (std::size_t b = 0; b < m.arity.size(); ++b)
            cornerOffset[b + 1] = cornerOffset[b] + m.arity[b];
        corners2.resize(std::size_t(cornerOffset.back()));
        for (std::size_t b = 0; b < m.arity.size(); ++b) {
            const int32_t a = m.arity[b];
            const int32_t* f = m.face(int32_t(b), 0);
            c.resize(a);
            for (int32_t i = 0; i < a; ++i) c[i] = m.positions[f[i]];
            PolygonPlane& pl = planes[b];
            pl = polygonPlane(c.data(), c.size());
            Vec2* p2 = corners2.data() + cornerOffset[b];
            for (int32_t i = 0; i < a; ++i) p2[i] = pl.project(c[i]);
            if (m.tip[b] < 1) continue;
            p.assign(p2, p2 + a);
            triangulatePolygon(t, p.data(), p.size());
            double sum = 0.0;
            std::size_t first = triCdf.size();
            for (std::size_t k = 0; k + 2 < t.size() + 0; k += 3) {
                Vec3 tri[3] = {c[t[k]], c[t[k + 1]], c[t[k + 2]]};
                sum += polygonArea(tri, 3);
                triCdf.push_back(sum);
                tris.insert(tris.end(), {t[k], t[k + 1], t[k + 2]});
            }
            if (!(sum > 0.0) || !std::isfinite(sum)) {  // degenerate: no roots here
                triCdf.resize(first);
                tris.resize(first * 3);
                continue;
            }
            for (std::size_t k = first; k < triCdf.size(); ++k) triCdf[k] /= sum;
            triCdf.back() = 1.0;
            triOffset.push_back(int64_t(triCdf.size()));
            bundles.push_back(int32_t(b));
            totalArea += sum;
            cdf.push_back(totalArea);
        }
        for (double& x : cdf) x /= totalArea;
        if (!cdf.empty()) cdf.back() = 1.0;
    }

    // Root point of sample s of count: stratified over the area CDF, then uniform in a triangle.
    void sample(const MeshData& m, uint64_t seed, uint64_t stream0, uint64_t s, uint64_t count,
                int32_t& bundleOut, Vec3& pointOut) const
    {
        double u = (double(s) + uniform01(seed, stream0 + kStratum, s)) / double(count);
        std::size_t e = std::size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
        if (e >= bundles.size()) e = bundles.size() - 1;
        const int32_t b = bundles[e];
        const double* tc = triCdf.data() + triOffset[e];
        const std::size_t nt = std::size_t(triOffset[e + 1] - triOffset[e]);
        double r = uniform01(seed, stream0 + kTriangle, s);
        std::size_t k = std::size_t(std::upper_bound(tc, tc + nt, r) - tc);
        if (k >= nt) k = nt - 1;
        const int32_t* tri = tris.data() + 3 * (triOffset[e] + int64_t(k));
        const int32_t* f = m.face(b, 0);
        double r1 = std::sqrt(uniform01(seed, stream0 + kBary1, s));
        double r2 = uniform01(seed, stream0 + kBary2, s);
        const Vec3& A = m.positions[f[tri[0]]];
        const Vec3& B = m.positions[f[tri[1]]];
        const Vec3& C = m.positions[f[tri[2]]];
        pointOut = (1.0 - r1) * A + r1 * (1.0 - r2) * B + r1 * r2 * C;
        bundleOut = b;
    }
};

// Greedy dart throwing over candidates visited in a seeded random order: deterministic, and
// the accepted set is kept in candidate (bundle-coherent) order.
std::vector<uint64_t> poissonSelect(const std::vector<Vec3>& cand, uint64_t want, double radius,
                                    uint64_t seed)
{
    const std::size_t M = cand.size();
    std::vector<uint64_t> order(M);
    std::iota(order.begin(), order.end(), 0);
    std::vector<uint64_t> key(M);
    for (std::size_t i = 0; i < M; ++i) key[i] = hash3(seed, kShuffle, i);
    std::sort(order.begin(), order.end(), [&](uint64_t a, uint64_t b) {
        return key[a] < key[b] || (key[a] == key[b] && a < b);
    });

    const double cell = radius;
    const double r2 = radius * radius;
    auto cellKey = [&](int64_t x, int64_t y, int64_t z) {
        // Unsigned products: they wrap (a hash), where signed ones would overflow.
        return uint64_t(x) * 73856093u ^ uint64_t(y) * 19349663u ^ uint64_t(z) * 83492791u;
    };
    std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
    grid.reserve(std::size_t(want) * 2);
    std::vector<uint8_t> taken(M, 0);
    uint64_t accepted = 0;
    for (std::size_t oi = 0; oi < M && accepted < want; ++oi) {
        const uint64_t c = order[oi];
        const Vec3& p = cand[c];
        int64_t gx = int64_t(std::floor(p.x / cell)), gy = int64_t(std::floor(p.y / cell)),
                gz = int64_t(std::floor(p.z / cell));
        bool ok = true;
        for (int64_t dx = -1; dx <= 1 && ok; ++dx)
            for (int64_t dy = -1; dy <= 1 && ok; ++dy)
                for (int64_t dz = -1; dz <= 1 && ok; ++dz) {
                    auto it = grid.find(cellKey(gx + dx, gy + dy, gz + dz));
                    if (it == grid.end()) continue;
                    for (uint32_t q : it->second) {
                        Vec3 d = cand[q] - p;
                        if (d.x * d.x + d.y * d.y + d.z * d.z < r2) { ok = false; break; }
                    }
                }
        if (!ok) continue;
        grid[cellKey(gx, gy, gz)].push_back(uint32_t(c));
        taken[c] = 1;
        ++accepted;
    }
    // Too few fit at this radius: top up in the same order so the count stays exact.
    for (std::size_t oi = 0; oi < M && accepted < want; ++oi)
        if (!taken[order[oi]]) { taken[order[oi]] = 1; ++accepted; }
    std::vector<uint64_t> out;
    out.reserve(std::size_t(want));
    for (std::size_t i = 0; i < M; ++i)
        if (taken[i]) out.push_back(i);
    return out;
}

// The arrays with one value (or three) a strand, reserved together before anything is written
// (a wrapped array that is too small refuses here); fresh memory gets huge-page advice.
void reserveStrandArrays(Strands& st, std::size_t N)
{
    const bool fresh = st.bundleIds.capacity() < N || st.rootPoints.capacity() < 3 * N ||
                       st.weightOffsets.capacity() < N + 1 || st.groupIds.capacity() < N;
    st.bundleIds.reserve(N);
    st.rootPoints.reserve(3 * N);
    st.weightOffsets.reserve(N + 1);
    st.groupIds.reserve(N);
    if (fresh)
        adviseHugePages({extentOf(st.bundleIds), extentOf(st.rootPoints),
                         extentOf(st.weightOffsets), extentOf(st.groupIds)});
}

} // namespace
// The grid of the dart throwing has cells of the radius, indexed by int64: the mesh's extent
// over the radius must stay far inside that range (2^40 cells from the origin), so a radius
// such as 1e-300 is refused instead of overflowing the cell indices.
void checkPoissonRadius(const MeshData& m, double radius)
{
    double extent = 0.0;
    for (const Vec3& p : m.positions)
        extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const double smallest = extent / double(uint64_t(1) << 40);
    if (!(radius >= smallest) || !(radius > 0.0))
        internal::throwError(ErrorCode::InvalidArgument, "grow: the Poisson radius ", radius,
                             " is too small for this mesh (coordinates up to ", extent,
                             "; the smallest radius is ", smallest, ")");
}

double meanStrandPoints(const MeshData& m, const SynthesisOptions& o)
{
    const int32_t sps = std::max(1, o.samplesPerSegment);
    double sum = 0.0;
    std::size_t n = 0;
    for (int32_t tip : m.tip) {
        if (tip < 1) continue;
        sum += o.pointsPerStrand > 0 ? double(o.pointsPerStrand) : double(tip) * sps + 1.0;
        ++n;
    }
    return n ? sum / double(n) : 0.0;
}

// The bytes grow() allocates for N strands: per strand its root (bundle id, point, weights
// offset and mean value weights, group id), offsets, and its points (float x, y, z and width),
// with the points and the arity averaged over the root faces by area as the roots fall; the
// Poisson candidates (8 per strand) on top.
double growBytes(const MeshData& m, const FaceSampler& fs, uint64_t N, const GrowOptions& opt)
{
    const int32_t sps = std::max(1, opt.synthesis.samplesPerSegment);
    double points = 0.0, arity = 0.0, before = 0.0;
    for (std::size_t i = 0; i < fs.bundles.size(); ++i) {
        const int32_t b = fs.bundles[i];
        const double share = fs.cdf[i] - before;
        before = fs.cdf[i];
        points += share * (opt.synthesis.pointsPerStrand > 0
                               ? double(opt.synthesis.pointsPerStrand)
                               : double(m.tip[b]) * sps + 1.0);
        arity += share * double(m.arity[b]);
    }
    const double perStrand = 4 + 24 + 8 + 8 * arity + 4 + 2 * 8 + 16 * points;
    const double poisson = opt.poisson ? 8.0 * (24 + 4) : 0.0;
    return double(N) * (perStrand + poisson);
}

} // namespace internal

Strands grow(const HairMesh& mesh, const GrowOptions& opt)
{
    Strands st;
    growInto(st, mesh, opt);
    return st;
}

// Every check, then the roots (in parallel), their weights, and synthesis, all into st's own
// arrays (new memory only where they are too small, with huge-page advice before the writing
// threads first touch it).
void growInto(Strands& st, const HairMesh& mesh, const GrowOptions& opt)
{
    using namespace internal;
    const MeshData& m = internal::meshData(mesh);
    checkSynthesisOptions(opt.synthesis);
    if (opt.count < 0)
        throw Error(ErrorCode::InvalidArgument, "grow: the strand count is negative");
    if (!std::isfinite(opt.density) || opt.density < 0.0)
        throw Error(ErrorCode::InvalidArgument,
                    "grow: the density must be finite and non-negative");
    if (opt.poisson && (!std::isfinite(opt.poissonRadius) || opt.poissonRadius < 0.0))
        throw Error(ErrorCode::InvalidArgument,
                    "grow: the Poisson radius must be finite and non-negative");
    for (const Vec3& p : m.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument,
                        "grow: the mesh has non-finite vertex positions");
        if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate ||
            std::abs(p.z) > kMaxCoordinate)
            internal::throwError(ErrorCode::InvalidArgument,
                                 "grow: the mesh has coordinates beyond +-", kMaxCoordinate,
                                 " (strands are float and would overflow)");
    }

    FaceSampler fs;
    fs.build(m);
    uint64_t N = opt.count > 0 ? uint64_t(opt.count)
                               : uint64_t(std::llround(std::min(opt.density * fs.totalArea, 4e18)));
    if (fs.bundles.empty()) N = 0;
    // Points are float32 x3 + width: refuse what could never fit rather than die in the allocator.
    const uint64_t perStrand =
        opt.synthesis.pointsPerStrand > 0 ? uint64_t(opt.synthesis.pointsPerStrand) : 0;
    if (N > (uint64_t(1) << 31) || (perStrand && N * perStrand > (uint64_t(1) << 36)))
        internal::throwError(ErrorCode::InvalidArgument, "grow: ", N,
                             " strands is more than this library grows in one call");
    checkMemory(growBytes(m, fs, N, opt), "grow: " + std::to_string(N) + " strands");
    reserveStrandArrays(st, std::size_t(N));  // may refuse wrapped arrays: nothing written yet

    StrandsState::setValid(st, false);  // until every array is written
    st.synthesis = opt.synthesis;
    st.topologyHash = mesh.topologyHash();
    st.lodOrder.clear();
    if (N == 0) {
        for (auto* b : {&st.offsets, &st.weightOffsets}) b->assign(1, 0);
        st.points.clear();
        st.widths.clear();
        st.bundleIds.clear();
        st.groupIds.clear();
        st.weights.clear();
        st.rootPoints.clear();
        StrandsState::setValid(st, true);
        st.tagChanged();
        return;
    }
    st.bundleIds.resize(N);
    st.rootPoints.resize(3 * N);
    if (!opt.poisson) {
        parallelChunks(N, 4096, opt.progress, 0.0, 0.2, [&](std::size_t b, std::size_t e) {
            for (std::size_t s = b; s < e; ++s) {
                Vec3 p;
                fs.sample(m, opt.seed, 0, s, N, st.bundleIds[s], p);
                st.rootPoints[3 * s] = p.x;
                st.rootPoints[3 * s + 1] = p.y;
                st.rootPoints[3 * s + 2] = p.z;
            }
        });
    } else {
        const uint64_t M = N * 8;
        std::vector<Vec3> cand(M);
        std::vector<int32_t> candBundle(M);
        parallelChunks(M, 4096, opt.progress, 0.0, 0.1, [&](std::size_t b, std::size_t e) {
            for (std::size_t s = b; s < e; ++s)
                fs.sample(m, opt.seed, 16, s, M, candBundle[s], cand[s]);
        });
        // Random sequential packing jams near 0.55 coverage; 0.75 sqrt(A/N) leaves margin.
        double radius = opt.poissonRadius > 0.0 ? opt.poissonRadius
                                                : 0.75 * std::sqrt(fs.totalArea / double(N));
        checkPoissonRadius(m, radius);
        auto pick = poissonSelect(cand, N, radius, opt.seed);
        for (std::size_t s = 0; s < N; ++s) {
            st.bundleIds[s] = candBundle[pick[s]];
            const Vec3& p = cand[pick[s]];
            st.rootPoints[3 * s] = p.x;
            st.rootPoints[3 * s + 1] = p.y;
            st.rootPoints[3 * s + 2] = p.z;
        }
        if (opt.progress && !opt.progress(0.2)) throw Error(ErrorCode::Cancelled, "cancelled");
    }

    st.weightOffsets.resize(N + 1);
    st.weightOffsets[0] = 0;
    for (std::size_t s = 0; s < N; ++s)
        st.weightOffsets[s + 1] = st.weightOffsets[s] + m.arity[st.bundleIds[s]];
    const std::size_t W = std::size_t(st.weightOffsets[N]);
    if (st.weights.capacity() < W) {
        st.weights.reserve(W);
        adviseHugePages({extentOf(st.weights)});
    }
    st.weights.resize(W);
    st.groupIds.resize(N);
    std::fill(st.groupIds.begin(), st.groupIds.end(), 0);
    // Mean value coordinates in the root face's best-fit plane (as meanValueCoordinates3, with
    // the projection done once per face).
    parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            const int32_t bundle = st.bundleIds[s];
            Vec3 x(st.rootPoints[3 * s], st.rootPoints[3 * s + 1], st.rootPoints[3 * s + 2]);
            meanValueCoordinates(st.weights.data() + st.weightOffsets[s],
                                 fs.corners2.data() + fs.cornerOffset[bundle],
                                 std::size_t(m.arity[bundle]), fs.planes[bundle].project(x));
        }
    });
    ProgressFn sub;
    if (opt.progress) sub = [&](double f) { return opt.progress(0.2 + 0.8 * f); };
    synthesize(st, m, sub);
    bitReversedOrder(st.lodOrder, std::size_t(N));
    StrandsState::setValid(st, true);
    st.tagChanged();
}

} // namespace hairmesh
