// SPDX-License-Identifier: Apache-2.0
// Subdivision (issue 3): one Catmull-Clark level over all bundles of a 10-layer hair mesh with
// 20,000 root faces, against OpenSubdiv alone computing the same positions in the same run:
// per layer a Far::TopologyRefiner from a TopologyDescriptor, RefineUniform(1) and
// Far::PrimvarRefiner interpolating the layer's positions (the peer), and the interpolation
// alone with the refiners already built (the floor). Also a partial subdivision of 1% of the
// bundles. Single-threaded like OpenSubdiv's CPU refinement.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/subdiv.hpp>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

using namespace hairmesh;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using Clock = std::chrono::steady_clock;

namespace {

struct Point {
    Vec3 p;
    void Clear(void* = nullptr) { p = Vec3(0.0); }
    void AddWithWeight(const Point& s, double w) { p += w * s.p; }
};

// A 200 x 100 grid of quads on a bumpy sheet, extruded to layers 0..9 with some bend.
HairMesh makeMesh()
{
    HairMesh m = fixtures::gridMesh(200, 100, [](int i, int j) {
        return Vec3(i, j, 0.3 * std::sin(0.1 * i) * std::cos(0.13 * j));
    });
    for (int k = 0; k < 9; ++k) {
        ExtrudeOptions o;
        o.mode = ExtrudeOptions::Mode::Translate;
        o.translation = Vec3(0.05 * k, 0.02 * k * k, 1.0);
        m.extrudeAll(o);
    }
    return m;
}

double ms(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Peer {
    std::vector<std::unique_ptr<Far::TopologyRefiner>> refiners;
    std::vector<std::vector<Point>> src, dst;
};

// OpenSubdiv alone: one refiner per layer's face set, refined once, positions interpolated.
void buildPeer(const HairMesh& m, Peer& peer)
{
    peer.refiners.clear();
    peer.src.clear();
    peer.dst.clear();
    const auto layers = m.vertexLayers();
    const auto pos = m.positions();
    std::vector<int32_t> local(m.vertexCount(), -1);
    for (int32_t k = 0; k < m.layerCount(); ++k) {
        std::vector<int32_t> counts, verts;
        std::vector<Point> src;
        for (std::size_t v = 0; v < m.vertexCount(); ++v)
            if (layers[v] == k) {
                local[v] = int32_t(src.size());
                src.push_back({pos[v]});
            }
        for (int32_t b = 0; b < int32_t(m.bundleCount()); ++b) {
            if (m.bundleTip(b) < k) continue;
            auto f = m.bundleFace(b, k);
            counts.push_back(int32_t(f.size()));
            for (int32_t v : f)
                verts.push_back(local[v]);
        }
        Far::TopologyDescriptor desc;
        desc.numVertices = int(src.size());
        desc.numFaces = int(counts.size());
        desc.numVertsPerFace = counts.data();
        desc.vertIndicesPerFace = verts.data();
        Sdc::Options so;
        so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
        using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
        std::unique_ptr<Far::TopologyRefiner> r(
            Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, so)));
        r->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
        std::vector<Point> dst(r->GetLevel(1).GetNumVertices());
        Far::PrimvarRefinerReal<double>(*r).Interpolate(1, src, dst);
        peer.refiners.push_back(std::move(r));
        peer.src.push_back(std::move(src));
        peer.dst.push_back(std::move(dst));
    }
}

// OpenSubdiv with one refiner for the root layer reused for every layer (valid here: every
// layer of this mesh is a relabelled copy of the root layer), interpolating all layers.
double sharedRefiner(const HairMesh& m, std::vector<std::vector<Point>>& out)
{
    auto t0 = Clock::now();
    const auto pos = m.positions();
    const int32_t L = m.layerCount();
    const int32_t B = int32_t(m.bundleCount());
    std::vector<int32_t> counts(B), verts;
    std::vector<int32_t> local(m.vertexCount(), -1);
    int32_t n = 0;
    for (int32_t b = 0; b < B; ++b) {
        auto f = m.bundleFace(b, 0);
        counts[b] = int32_t(f.size());
        for (int32_t v : f) {
            if (local[v] < 0) local[v] = n++;
            verts.push_back(local[v]);
        }
    }
    Far::TopologyDescriptor desc;
    desc.numVertices = n;
    desc.numFaces = B;
    desc.numVertsPerFace = counts.data();
    desc.vertIndicesPerFace = verts.data();
    Sdc::Options so;
    so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> r(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, so)));
    r->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
    out.assign(L, {});
    std::vector<Point> src(n);
    for (int32_t k = 0; k < L; ++k) {
        for (int32_t b = 0; b < B; ++b) {
            auto f0 = m.bundleFace(b, 0);
            auto fk = m.bundleFace(b, k);
            for (std::size_t i = 0; i < f0.size(); ++i)
                src[local[f0[i]]].p = pos[fk[i]];
        }
        out[k].resize(r->GetLevel(1).GetNumVertices());
        Far::PrimvarRefinerReal<double>(*r).Interpolate(1, src, out[k]);
    }
    return ms(t0, Clock::now());
}

void interpolateOnly(Peer& peer)
{
    for (std::size_t k = 0; k < peer.refiners.size(); ++k)
        Far::PrimvarRefinerReal<double>(*peer.refiners[k]).Interpolate(1, peer.src[k], peer.dst[k]);
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv)
{
    // "ours [THREADS]": only our full subdivision, for profiling.
    const bool oursOnly = argc > 1 && std::string(argv[1]) == "ours";
    if (oursOnly && argc > 2) setMaxThreads(std::atoi(argv[2]));
    const HairMesh mesh = makeMesh();
    const int reps = 7;
    std::printf("mesh: %zu bundles, %d layers, %zu vertices, %zu faces; one Catmull-Clark level; "
                "median of %d\n\n",
                mesh.bundleCount(), mesh.layerCount(), mesh.vertexCount(), mesh.faceCount(), reps);
    const int threads = maxThreads();
    std::vector<double> ours, ours1, peerFull, peerInterp, peerShared, partial;
    std::size_t resultVertices = 0, peerVertices = 0;
    std::vector<int32_t> some;
    for (int32_t b = 0; b < int32_t(mesh.bundleCount()); b += 100)
        some.push_back(b);
    for (int r = 0; r < reps; ++r) {
        {
            HairMesh m = mesh;
            auto t0 = Clock::now();
            subdivideAll(m, SubdivScheme::CatmullClark, 1);
            auto t1 = Clock::now();
            ours.push_back(ms(t0, t1));
            resultVertices = m.vertexCount();
        }
        if (oursOnly) continue;
        {
            setMaxThreads(1);
            HairMesh m = mesh;
            auto t0 = Clock::now();
            subdivideAll(m, SubdivScheme::CatmullClark, 1);
            auto t1 = Clock::now();
            ours1.push_back(ms(t0, t1));
            setMaxThreads(threads);
        }
        {
            Peer peer;
            auto t0 = Clock::now();
            buildPeer(mesh, peer);
            auto t1 = Clock::now();
            peerFull.push_back(ms(t0, t1));
            auto t2 = Clock::now();
            interpolateOnly(peer);
            auto t3 = Clock::now();
            peerInterp.push_back(ms(t2, t3));
            peerVertices = 0;
            for (auto& d : peer.dst)
                peerVertices += d.size();
        }
        {
            std::vector<std::vector<Point>> out;
            peerShared.push_back(sharedRefiner(mesh, out));
        }
        {
            HairMesh m = mesh;
            auto t0 = Clock::now();
            subdivide(m, SubdivScheme::CatmullClark, some, 1);
            auto t1 = Clock::now();
            partial.push_back(ms(t0, t1));
        }
    }
    if (oursOnly) {
        std::printf("ours: %.1f ms\n", median(ours));
        return 0;
    }
    if (resultVertices != peerVertices) {
        std::printf("vertex counts differ: ours %zu, OpenSubdiv %zu\n", resultVertices,
                    peerVertices);
        return 1;
    }
    const double o = median(ours), o1 = median(ours1), p = median(peerFull), i = median(peerInterp);
    std::printf("| operation | time (ms) | ours 1 thread / this | ours %d threads / this "
                "|\n|---|---:|---:|---:|\n",
                threads);
    std::printf(
        "| subdivideAll, Catmull-Clark, 1 level (ours, new hair mesh), 1 thread | %.1f | | |\n",
        o1);
    std::printf(
        "| subdivideAll, Catmull-Clark, 1 level (ours, new hair mesh), %d threads | %.1f | | |\n",
        threads, o);
    std::printf("| OpenSubdiv alone: per layer refiner + RefineUniform(1) + PrimvarRefiner | %.1f "
                "| %.2f | %.2f |\n",
                p, o1 / p, o / p);
    const double sh = median(peerShared);
    std::printf("| OpenSubdiv, one refiner for the root layer reused on all 10 layers | %.1f | "
                "%.2f | %.2f |\n",
                sh, o1 / sh, o / sh);
    std::printf("| OpenSubdiv PrimvarRefiner::Interpolate only (refiners prebuilt) | %.1f | %.2f | "
                "%.2f |\n",
                i, o1 / i, o / i);
    std::printf("| subdivide 1%% of the bundles (%zu), Catmull-Clark, 1 level (ours, %d threads) | "
                "%.1f | | |\n",
                some.size(), threads, median(partial));
    std::printf("\nresult: %zu vertices (the same count as OpenSubdiv's refined layers)\n",
                resultVertices);
    return 0;
}
