// SPDX-License-Identifier: Apache-2.0
// Density grids: of strands (each segment a truncated cone, rasterize.hpp) and of a hair mesh
// without strands (each bundle's expected strand count carried by a few virtual strands that
// sweep its prisms layer by layer). Work is cut into chunks fixed by the input alone, each
// chunk rasterised into its own grid, and the grids summed in a fixed order: the same bits at
// any thread count.
#include "volume/rasterize.hpp"
#include "volume/volume_impl.hpp"

#include <hairmesh/geometry.hpp>
#include <hairmesh/strands.hpp>

#include "util/error.hpp"

#include <glm/geometric.hpp>
#include <openvdb/tools/Composite.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace hairmesh {
namespace internal {
namespace {

using openvdb::Coord;
using openvdb::FloatGrid;

// One chunk's result.
struct ChunkOut {
    FloatGrid::Ptr grid;
    double r2L = 0.0, rL = 0.0; // sums for the mean fibre radius
};

// Chunks [0, chunkCount) in waves of 16 (a fixed number, not the thread count), each wave in
// parallel, summed pairwise in a fixed tree and then into the result. Progress after a wave.
FloatGrid::Ptr rasterizeChunks(std::size_t chunkCount, double h,
                               const std::function<void(std::size_t, ChunkOut&)>& body,
                               const ProgressFn& progress, double& meanRadius)
{
    const std::size_t wave = 16;
    FloatGrid::Ptr result = FloatGrid::create(0.0f);
    double r2L = 0.0, rL = 0.0;
    for (std::size_t w0 = 0; w0 < chunkCount; w0 += wave) {
        const std::size_t n = std::min(wave, chunkCount - w0);
        std::vector<ChunkOut> outs(n);
        tbb::parallel_for(std::size_t(0), n, [&](std::size_t c) {
            outs[c].grid = FloatGrid::create(0.0f);
            body(w0 + c, outs[c]);
        });
        for (std::size_t step = 1; step < n; step *= 2) {
            std::vector<std::size_t> lefts;
            for (std::size_t i = 0; i + step < n; i += 2 * step)
                lefts.push_back(i);
            tbb::parallel_for(std::size_t(0), lefts.size(), [&](std::size_t k) {
                std::size_t i = lefts[k];
                openvdb::tools::compSum(outs[i].grid->tree(), outs[i + step].grid->tree());
            });
        }
        openvdb::tools::compSum(result->tree(), outs[0].grid->tree());
        for (const ChunkOut& o : outs) {
            r2L += o.r2L;
            rL += o.rL;
        }
        if (progress && !progress(double(w0 + n) / double(chunkCount)))
            throw Error(ErrorCode::Cancelled, "volume: cancelled");
    }
    meanRadius = rL > 0.0 ? r2L / rL : 0.0;
    (void)h;
    return result;
}

// A sink adding hair volume / h^3 to a grid.
struct GridSink {
    FloatGrid::Accessor acc;
    float scale;
    void operator()(int i, int j, int k, double v)
    {
        const float add = float(v) * scale;
        acc.modifyValue(Coord(i, j, k), [add](float& x) { x += add; });
    }
};

void checkRequestedVoxelSize(double h)
{
    if (!std::isfinite(h) || h < 0.0)
        throwError(ErrorCode::InvalidArgument,
                   "volume: the voxel size must be positive and finite (0: default), not ", h);
}

void checkVoxelSize(double h)
{
    if (!std::isfinite(h) || !(h > 0.0))
        throwError(ErrorCode::InvalidArgument,
                   "volume: the voxel size must be positive and finite, not ", h);
}

double boxVoxels(const double lo[3], const double hi[3], double h)
{
    double n = 1.0;
    for (int a = 0; a < 3; ++a)
        n *= std::floor(hi[a] / h + 1.5) - std::floor(lo[a] / h - 1.5) + 1.0;
    return n;
}

void checkEstimate(double voxels, const double lo[3], const double hi[3], double h, double limit)
{
    // Values and the tree's masks, and the chunk grids of one wave beside the result.
    const double bytes = std::min(voxels, boxVoxels(lo, hi, h)) * 4.0 * 2.5;
    checkMemory("volume", bytes, memoryLimit(limit));
}

} // namespace
} // namespace internal

double defaultVoxelSize(Units units, const Vec3& lo, const Vec3& hi)
{
    const double mpu = metresPerUnit(units);
    if (mpu > 0.0) return 0.001 / mpu;
    double e = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    return e > 0.0 ? e / 256.0 : 1.0;
}

Volume Volume::fromStrands(const Strands& s, const VolumeOptions& opt)
{
    using namespace internal;
    const std::size_t S = s.strandCount();
    const std::size_t P = s.pointCount();
    if (S == 0 || P == 0)
        throw Error(ErrorCode::InvalidArgument, "volume: no strands to rasterise");
    if (s.widths.size() != P || s.offsets.size() != S + 1 || s.offsets[S] != int64_t(P))
        throw Error(ErrorCode::InvalidArgument, "volume: strand arrays of inconsistent sizes");
    checkRequestedVoxelSize(opt.voxelSize);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    double maxR = 0.0;
    for (std::size_t p = 0; p < P; ++p) {
        for (int a = 0; a < 3; ++a) {
            const double x = s.points[3 * p + a];
            if (!std::isfinite(x))
                throwError(ErrorCode::InvalidArgument, "volume: strand point ", p,
                           " is not finite");
            lo[a] = std::min(lo[a], x);
            hi[a] = std::max(hi[a], x);
        }
        const float w = s.widths[p];
        if (!std::isfinite(w) || w < 0.0f)
            throwError(ErrorCode::InvalidArgument, "volume: strand width ", p,
                       " is negative or not finite");
        maxR = std::max(maxR, 0.5 * double(w));
    }
    for (int a = 0; a < 3; ++a) {
        lo[a] -= maxR;
        hi[a] += maxR;
    }
    const double h = opt.voxelSize > 0.0 ? opt.voxelSize
                                         : defaultVoxelSize(opt.units, Vec3(lo[0], lo[1], lo[2]),
                                                            Vec3(hi[0], hi[1], hi[2]));
    checkVoxelSize(h);

    auto segment = [&](std::size_t q, SegmentIn& g) {
        for (int a = 0; a < 3; ++a) {
            g.p0[a] = s.points[3 * q + a];
            g.p1[a] = s.points[3 * q + 3 + a];
        }
        g.r0 = 0.5 * double(s.widths[q]);
        g.r1 = 0.5 * double(s.widths[q + 1]);
        g.weight = 1.0;
    };
    // Size before any allocation, and whether there is any hair at all.
    double voxels = 0.0, volume = 0.0;
    for (std::size_t i = 0; i < S; ++i)
        for (int64_t q = s.offsets[i]; q + 1 < s.offsets[i + 1]; ++q) {
            SegmentIn g;
            segment(std::size_t(q), g);
            voxels += segmentVoxelEstimate(g, h);
            double L = std::sqrt((g.p1[0] - g.p0[0]) * (g.p1[0] - g.p0[0]) +
                                 (g.p1[1] - g.p0[1]) * (g.p1[1] - g.p0[1]) +
                                 (g.p1[2] - g.p0[2]) * (g.p1[2] - g.p0[2]));
            volume += L * (g.r0 * g.r0 + g.r0 * g.r1 + g.r1 * g.r1);
        }
    if (!(volume > 0.0))
        throw Error(ErrorCode::InvalidArgument,
                    "volume: the strands have no volume (no segment of positive length and width)");
    checkEstimate(voxels, lo, hi, h, opt.memoryLimit);

    // Chunks of about 32k points, fixed by the strands alone.
    std::vector<std::size_t> starts{0};
    for (std::size_t i = 0, acc = 0; i < S; ++i) {
        acc += std::size_t(s.offsets[i + 1] - s.offsets[i]);
        if (acc >= 32768 && i + 1 < S) {
            starts.push_back(i + 1);
            acc = 0;
        }
    }
    starts.push_back(S);
    const float scale = float(1.0 / (h * h * h));
    double meanR = 0.0;
    FloatGrid::Ptr grid = rasterizeChunks(
        starts.size() - 1, h,
        [&](std::size_t c, ChunkOut& out) {
            GridSink sink{out.grid->getAccessor(), scale};
            for (std::size_t i = starts[c]; i < starts[c + 1]; ++i)
                for (int64_t q = s.offsets[i]; q + 1 < s.offsets[i + 1]; ++q) {
                    SegmentIn g;
                    segment(std::size_t(q), g);
                    depositSegment(g, h, sink);
                    double dx = g.p1[0] - g.p0[0], dy = g.p1[1] - g.p0[1], dz = g.p1[2] - g.p0[2];
                    double L = std::sqrt(dx * dx + dy * dy + dz * dz);
                    double r = 0.5 * (g.r0 + g.r1);
                    out.r2L += r * r * L;
                    out.rL += r * L;
                }
        },
        opt.progress, meanR);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
    return makeVolume(grid, "density", opt.units, meanR);
}

namespace {

// The virtual strands of one bundle: roots on a low-discrepancy (Kronecker) sequence over the
// root face's triangles by area, like grow()'s uniform roots; each carries count / M strands.
struct BundleSampler {
    std::vector<Vec3> corners;
    std::vector<Vec2> flat;
    std::vector<int32_t> tris;
    std::vector<double> cdf;
    double area = 0.0;

    bool build(const HairMesh& mesh, int32_t b)
    {
        Span<const int32_t> f = mesh.bundleFace(b, 0);
        const Span<const Vec3> pos = mesh.positions();
        corners.resize(f.size());
        for (std::size_t i = 0; i < f.size(); ++i)
            corners[i] = pos[f[i]];
        PolygonPlane pl = polygonPlane(corners.data(), corners.size());
        flat.resize(f.size());
        for (std::size_t i = 0; i < f.size(); ++i)
            flat[i] = pl.project(corners[i]);
        triangulatePolygon(tris, flat.data(), flat.size());
        cdf.clear();
        area = 0.0;
        for (std::size_t k = 0; k + 2 < tris.size(); k += 3) {
            Vec3 t[3] = {corners[tris[k]], corners[tris[k + 1]], corners[tris[k + 2]]};
            area += polygonArea(t, 3);
            cdf.push_back(area);
        }
        return area > 0.0 && std::isfinite(area);
    }

    Vec3 root(std::size_t s) const
    {
        const double a1 = 0.7548776662466927, a2 = 0.5698402909980532; // R2 sequence
        double x = std::fmod(0.5 + double(s) * a1, 1.0) * area;
        double y = std::fmod(0.5 + double(s) * a2, 1.0);
        std::size_t k = std::size_t(std::upper_bound(cdf.begin(), cdf.end(), x) - cdf.begin());
        if (k >= cdf.size()) k = cdf.size() - 1;
        const double prev = k ? cdf[k - 1] : 0.0;
        double u = std::min(1.0, std::max(0.0, (x - prev) / std::max(1e-300, cdf[k] - prev)));
        const double r1 = std::sqrt(u);
        const Vec3& A = corners[tris[3 * k]];
        const Vec3& B = corners[tris[3 * k + 1]];
        const Vec3& C = corners[tris[3 * k + 2]];
        return (1.0 - r1) * A + r1 * (1.0 - y) * B + r1 * y * C;
    }
};

} // namespace

Volume Volume::fromMesh(const HairMesh& mesh, const GrowOptions& grow, const VolumeOptions& opt)
{
    using namespace internal;
    const std::size_t B = mesh.bundleCount();
    const Span<const Vec3> pos = mesh.positions();
    for (const Vec3& p : pos)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorCode::InvalidArgument, "volume: the mesh has non-finite positions");
    checkRequestedVoxelSize(opt.voxelSize);
    const SynthesisOptions& syn = grow.synthesis;
    if (!std::isfinite(syn.rootWidth) || !std::isfinite(syn.tipWidth) || syn.rootWidth < 0 ||
        syn.tipWidth < 0)
        throw Error(ErrorCode::InvalidArgument, "volume: strand widths must be finite and >= 0");
    if (grow.count < 0 || !std::isfinite(grow.density) || grow.density < 0)
        throw Error(ErrorCode::InvalidArgument, "volume: the strand count or density is negative");

    // Eligible bundles (tip >= 1, positive root area), their areas, the bounding box.
    std::vector<int32_t> bundles;
    std::vector<double> areas, maxArea;
    double total = 0.0;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    BundleSampler bs;
    std::vector<Vec3> face;
    for (std::size_t b = 0; b < B; ++b) {
        if (mesh.bundleTip(int32_t(b)) < 1 || !bs.build(mesh, int32_t(b))) continue;
        double amax = 0.0;
        for (int32_t k = 0; k <= mesh.bundleTip(int32_t(b)); ++k) {
            Span<const int32_t> f = mesh.bundleFace(int32_t(b), k);
            face.clear();
            for (int32_t v : f) {
                face.push_back(pos[v]);
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::min(lo[a], pos[v][a]);
                    hi[a] = std::max(hi[a], pos[v][a]);
                }
            }
            amax = std::max(amax, polygonArea(face.data(), face.size()));
        }
        bundles.push_back(int32_t(b));
        areas.push_back(bs.area);
        maxArea.push_back(amax);
        total += bs.area;
    }
    const double N = grow.count > 0 ? double(grow.count) : grow.density * total;
    if (bundles.empty() || !(N > 0.0))
        throw Error(ErrorCode::InvalidArgument,
                    "volume: the mesh grows no hair (no bundle with layers and area, or no count)");
    const Units units = opt.units != Units::None ? opt.units : mesh.units();
    const double h = opt.voxelSize > 0.0 ? opt.voxelSize
                                         : defaultVoxelSize(units, Vec3(lo[0], lo[1], lo[2]),
                                                            Vec3(hi[0], hi[1], hi[2]));
    checkVoxelSize(h);
    const double rootR = 0.5 * syn.rootWidth, tipR = 0.5 * syn.tipWidth;
    if (!(std::max(rootR, tipR) > 0.0))
        throw Error(ErrorCode::InvalidArgument, "volume: the strands have zero width");

    // Virtual strands per bundle: about 8 per voxel of its widest face, at most its strands.
    std::vector<std::size_t> virt(bundles.size());
    double voxels = 0.0;
    for (std::size_t e = 0; e < bundles.size(); ++e) {
        const double Nb = N * areas[e] / total;
        const double want = std::ceil(8.0 * maxArea[e] / (h * h));
        virt[e] = std::size_t(std::max(1.0, std::min({want, std::ceil(Nb), 1e7})));
        const int32_t tip = mesh.bundleTip(bundles[e]);
        // Each virtual strand spans about the bundle's length in voxels, 2 x 2 across.
        voxels += double(virt[e]) * (double(tip) * std::sqrt(maxArea[e]) / h + 4.0) * 4.0;
    }
    checkEstimate(voxels, lo, hi, h, opt.memoryLimit);

    int32_t sps = syn.samplesPerSegment;
    const float scale = float(1.0 / (h * h * h));
    const std::size_t perChunk = 8;
    const std::size_t chunks = (bundles.size() + perChunk - 1) / perChunk;
    double meanR = 0.0;
    FloatGrid::Ptr grid = rasterizeChunks(
        chunks, h,
        [&](std::size_t c, ChunkOut& out) {
            GridSink sink{out.grid->getAccessor(), scale};
            BundleSampler smp;
            std::vector<double> w;
            std::vector<Vec3> layer;
            CatmullRom cr;
            for (std::size_t e = c * perChunk; e < std::min(bundles.size(), (c + 1) * perChunk);
                 ++e) {
                const int32_t b = bundles[e];
                const int32_t tip = mesh.bundleTip(b);
                smp.build(mesh, b);
                const int32_t steps =
                    syn.pointsPerStrand > 0
                        ? std::max(1, int32_t(std::lround(double(syn.pointsPerStrand - 1) / tip)))
                        : std::max(1, sps);
                const double Nb = N * areas[e] / total;
                const double weight = Nb / double(virt[e]);
                w.resize(smp.corners.size());
                layer.resize(std::size_t(tip) + 1);
                for (std::size_t v = 0; v < virt[e]; ++v) {
                    meanValueCoordinates3(w.data(), smp.corners.data(), smp.corners.size(),
                                          smp.root(v));
                    for (int32_t k = 0; k <= tip; ++k) {
                        Span<const int32_t> f = mesh.bundleFace(b, k);
                        Vec3 p(0.0);
                        for (std::size_t i = 0; i < f.size(); ++i)
                            p += w[i] * pos[f[i]];
                        layer[std::size_t(k)] = p;
                    }
                    cr.build(layer.data(), layer.size(), syn.spline);
                    Vec3 prev = layer[0];
                    double rPrev = rootR;
                    for (int32_t k = 0; k < tip; ++k)
                        for (int32_t q = 1; q <= steps; ++q) {
                            const double t = double(k * steps + q) / double(tip * steps);
                            Vec3 p = q == steps ? layer[std::size_t(k) + 1]
                                                : cr.evaluate(std::size_t(k), double(q) / steps);
                            const double r = rootR + (tipR - rootR) * t;
                            SegmentIn g{
                                {prev.x, prev.y, prev.z}, {p.x, p.y, p.z}, rPrev, r, weight};
                            depositSegment(g, h, sink);
                            const double L = glm::length(p - prev);
                            const double rm = 0.5 * (rPrev + r);
                            out.r2L += weight * rm * rm * L;
                            out.rL += weight * rm * L;
                            prev = p;
                            rPrev = r;
                        }
                }
            }
        },
        opt.progress, meanR);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
    return makeVolume(grid, "density", units, meanR);
}

} // namespace hairmesh
