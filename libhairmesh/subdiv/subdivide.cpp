// Catmull-Clark and Loop subdivision of bundles (subdiv.hpp; rules in docs/subdivision.md).
//
// One level: every layer's faces that the stencils need go into one OpenSubdiv topology (the
// layers are disjoint vertex sets, so they refine as separate components of one mesh), refined
// uniformly once; positions come from Far::PrimvarRefiner. The child topology is built here,
// from the base level's face-edge relation: corner i of a bundle descends from corner i on the
// layer below, so edge i of the bundle's face on layer k+1 descends from edge i on layer k, and
// the new vertex of that edge gets the new vertex of the lower edge as its parent. Face points
// descend from face points of the same bundle and vertex points keep the old vertex id, so the
// parent relation stays one-to-many and child face c corresponds across layers.
#include "core/mesh_data.hpp"

#include <hairmesh/subdiv.hpp>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <unordered_set>

namespace hairmesh {

using internal::MeshData;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

// The primvar type PrimvarRefiner interpolates.
struct Point {
    Vec3 p;
    void Clear(void* = nullptr) { p = Vec3(0.0); }
    void AddWithWeight(const Point& s, double w) { p += w * s.p; }
};

struct LevelResult {
    std::unique_ptr<MeshData> data;
    std::vector<int32_t> faceMap;       // old face -> new face
    std::vector<int32_t> bundleOffsets; // old bundle b -> new bundles [o[b], o[b+1])
};

uint64_t edgeKey(int32_t a, int32_t b)
{
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// Layers that are relabelled copies of the layer below (same bundles, every vertex below with
// exactly one child) have the same refinement; one OpenSubdiv refiner serves such a run.
struct Run {
    int32_t k0 = 0, k1 = 0; // layers k0..k1
    std::unique_ptr<Far::TopologyRefiner> refiner;
    int32_t localCount = 0;
    // The new vertices of each layer of the run, in the same order on every layer: entry j on
    // layer k has id newStart[k] + j and, above k0, parent newStart[k - 1] + j.
    std::vector<int32_t> faceEntry;   // per OpenSubdiv face: entry of its face point, or -1
    std::vector<int32_t> edgeEntry;   // per OpenSubdiv edge: entry of its edge point, or -1
    std::vector<int32_t> source;      // per entry: OpenSubdiv child vertex, or -1 - edge
    std::vector<int32_t> parentBelow; // per entry, on layer k0 > 0: entry on layer k0 - 1
    std::vector<uint8_t> smooth;      // per edge: used by a selected face (else a midpoint)
};

// One level of subdivision of the selected bundles of m.
LevelResult refineOnce(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t V = int32_t(m.positions.size());
    const int32_t F = m.faceOffset[B];
    const bool loop = scheme == SubdivScheme::Loop;
    bool all = true;
    for (int32_t b = 0; b < B; ++b)
        all = all && sel[b];
    int32_t maxTip = 0;
    for (int32_t b = 0; b < B; ++b)
        maxTip = std::max(maxTip, m.tip[b]);
    const int32_t L = maxTip + 1;

    // Edges to split, per bundle edge (edge i joins corners i and i+1): all edges of selected
    // bundles, and edges of other bundles that descend from the same root edges.
    std::vector<int32_t> edgeOffset(B + 1, 0);
    for (int32_t b = 0; b < B; ++b)
        edgeOffset[b + 1] = edgeOffset[b] + m.arity[b];
    std::vector<uint8_t> split(edgeOffset[B], all ? 1 : 0);
    std::vector<int32_t> splitCount(B, 0);
    std::vector<uint8_t> touched; // corners of selected faces (all layers)
    std::vector<uint8_t> included(F, all ? 1 : 0);
    if (all) {
        for (int32_t b = 0; b < B; ++b)
            splitCount[b] = m.arity[b];
    } else {
        std::unordered_set<uint64_t> rootEdges;
        touched.assign(V, 0);
        for (int32_t b = 0; b < B; ++b) {
            if (!sel[b]) continue;
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i)
                rootEdges.insert(edgeKey(f0[i], f0[(i + 1) % a]));
            for (int64_t c = m.cornerOffset[b]; c < m.cornerOffset[b + 1]; ++c)
                touched[m.corners[c]] = 1;
        }
        for (int32_t b = 0; b < B; ++b) {
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i) {
                bool s = sel[b] || rootEdges.count(edgeKey(f0[i], f0[(i + 1) % a])) != 0;
                split[edgeOffset[b] + i] = s;
                splitCount[b] += s;
            }
            // A face enters the refinement when it is selected, has a split edge (so the edge
            // gets an OpenSubdiv index) or shares a vertex with a selected face (the stencils of
            // the moved vertices need their whole one-ring).
            for (int32_t k = 0; k <= m.tip[b]; ++k) {
                bool in = sel[b] || splitCount[b] > 0;
                const int32_t* f = m.face(b, k);
                for (int32_t i = 0; i < a && !in; ++i)
                    in = touched[f[i]] != 0;
                included[m.faceOffset[b] + k] = in;
            }
        }
    }

    // Loop needs triangles wherever its stencils reach.
    if (loop) {
        for (int32_t b = 0; b < B; ++b) {
            if (m.arity[b] == 3) continue;
            if (sel[b])
                throw Error(ErrorCode::InvalidOperation,
                            "subdivide: bundle " + std::to_string(b) + " has faces of " +
                                std::to_string(m.arity[b]) +
                                " corners; Loop subdivision needs triangles (use Catmull-Clark)");
            for (int32_t k = 0; k <= m.tip[b]; ++k)
                if (included[m.faceOffset[b] + k])
                    throw Error(
                        ErrorCode::InvalidOperation,
                        "subdivide: bundle " + std::to_string(b) + " (faces of " +
                            std::to_string(m.arity[b]) +
                            " corners) shares a vertex with the selection on layer " +
                            std::to_string(k) +
                            "; Loop subdivision needs triangles around the selected bundles");
        }
    }

    // Vertices by layer (ascending ids within a layer), and which layers copy the one below.
    std::vector<int32_t> layerStart(L + 1, 0), byLayer(V);
    for (int32_t v = 0; v < V; ++v)
        ++layerStart[m.layer[v] + 1];
    for (int32_t k = 0; k < L; ++k)
        layerStart[k + 1] += layerStart[k];
    {
        std::vector<int32_t> fill(layerStart.begin(), layerStart.end() - 1);
        for (int32_t v = 0; v < V; ++v)
            byLayer[fill[m.layer[v]]++] = v;
    }
    std::vector<uint8_t> copiesBelow(L, 0);
    {
        std::vector<int32_t> children(V, 0);
        for (int32_t v = 0; v < V; ++v)
            if (m.parent[v] >= 0) ++children[m.parent[v]];
        std::vector<uint8_t> onlyChildren(L, 1), endsHere(L, 0);
        for (int32_t v = 0; v < V; ++v)
            if (children[v] != 1) onlyChildren[m.layer[v]] = 0;
        for (int32_t b = 0; b < B; ++b)
            endsHere[m.tip[b]] = 1;
        for (int32_t k = 1; k < L; ++k)
            copiesBelow[k] = onlyChildren[k - 1] && !endsHere[k - 1] &&
                             layerStart[k + 1] - layerStart[k] == layerStart[k] - layerStart[k - 1];
        if (!all)
            for (int32_t b = 0; b < B; ++b)
                for (int32_t k = 1; k <= m.tip[b]; ++k)
                    if (included[m.faceOffset[b] + k] != included[m.faceOffset[b] + k - 1])
                        copiesBelow[k] = 0;
    }
    std::vector<Run> runs;
    std::vector<int32_t> runOf(L);
    for (int32_t k = 0; k < L; ++k) {
        if (k == 0 || !copiesBelow[k]) {
            runs.emplace_back();
            runs.back().k0 = k;
        }
        runs.back().k1 = k;
        runOf[k] = int32_t(runs.size()) - 1;
    }

    // OpenSubdiv's input per run: the included faces of its first layer in face-id order, their
    // vertices numbered compactly in ascending id order; higher layers of the run reuse the
    // numbering through the parent relation.
    std::vector<int32_t> local(V, -1);
    std::vector<int32_t> descFace(F, -1);
    std::vector<int32_t> vertsPerFace, faceVerts;
    Sdc::Options sdcOptions;
    sdcOptions.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    const Factory::Options options(loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdcOptions);
    for (Run& run : runs) {
        const int32_t k0 = run.k0;
        vertsPerFace.clear();
        faceVerts.clear();
        for (int32_t b = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i)
                local[f[i]] = 0;
        }
        for (int32_t j = layerStart[k0]; j < layerStart[k0 + 1]; ++j) {
            const int32_t v = byLayer[j];
            if (local[v] < 0) continue;
            local[v] = run.localCount++;
        }
        for (int32_t b = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            const int32_t df = int32_t(vertsPerFace.size());
            for (int32_t k = k0; k <= std::min(run.k1, m.tip[b]); ++k)
                descFace[m.faceOffset[b] + k] = df;
            vertsPerFace.push_back(m.arity[b]);
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i)
                faceVerts.push_back(local[f[i]]);
        }
        for (int32_t k = k0 + 1; k <= run.k1; ++k)
            for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                local[v] = local[m.parent[v]];
            }
        for (int32_t k = k0; k <= run.k1; ++k)
            for (int32_t j = layerStart[k]; j < layerStart[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                if (local[v] < 0) continue;
                const Vec3& p = m.positions[v];
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    throw Error(ErrorCode::InvalidArgument, "subdivide: vertex " +
                                                                std::to_string(v) +
                                                                " has a non-finite position");
            }
        if (vertsPerFace.empty()) continue; // nothing of this run is refined
        Far::TopologyDescriptor desc;
        desc.numVertices = run.localCount;
        desc.numFaces = int(vertsPerFace.size());
        desc.numVertsPerFace = vertsPerFace.data();
        desc.vertIndicesPerFace = faceVerts.data();
        run.refiner.reset(Factory::Create(desc, options));
        if (!run.refiner)
            throw Error(ErrorCode::InvalidOperation,
                        "subdivide: OpenSubdiv refused the topology of layer " +
                            std::to_string(k0));
        run.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
    }

    // Size of the result, checked before anything large is allocated.
    int64_t newCornerCount = 0, newBundleCount = 0, newFaceCount = 0;
    for (int32_t b = 0; b < B; ++b) {
        const int64_t layers = int64_t(m.tip[b]) + 1;
        if (sel[b]) {
            const int64_t children = loop ? 4 : m.arity[b];
            newBundleCount += children;
            newFaceCount += children * layers;
            newCornerCount += children * (loop ? 3 : 4) * layers;
        } else {
            newBundleCount += 1;
            newFaceCount += layers;
            newCornerCount += (int64_t(m.arity[b]) + splitCount[b]) * layers;
        }
    }

    // New vertices: per run, face points and split-edge points in bundle order on its first
    // layer; every layer of the run repeats that order.
    std::vector<int32_t> active;
    for (int32_t b = 0; b < B; ++b)
        if (splitCount[b] > 0) active.push_back(b);
    for (std::size_t ri = 0; ri < runs.size(); ++ri) {
        Run& run = runs[ri];
        if (!run.refiner) continue;
        const int32_t k0 = run.k0;
        const Far::TopologyLevel& base = run.refiner->GetLevel(0);
        run.faceEntry.assign(base.GetNumFaces(), -1);
        run.edgeEntry.assign(base.GetNumEdges(), -1);
        run.smooth.assign(base.GetNumEdges(), 0);
        const Run* below = k0 > 0 ? &runs[ri - 1] : nullptr;
        for (int32_t b : active) {
            if (m.tip[b] < k0) continue;
            const int32_t fid = m.faceOffset[b] + k0;
            const int32_t df = descFace[fid];
            Far::ConstIndexArray fe = base.GetFaceEdges(df);
            Far::ConstIndexArray feBelow = fe;
            if (below) feBelow = below->refiner->GetLevel(0).GetFaceEdges(descFace[fid - 1]);
            if (sel[b] && !loop) {
                run.faceEntry[df] = int32_t(run.source.size());
                run.source.push_back(base.GetFaceChildVertex(df));
                if (below) run.parentBelow.push_back(below->faceEntry[descFace[fid - 1]]);
            }
            for (int32_t i = 0; i < m.arity[b]; ++i) {
                if (!split[edgeOffset[b] + i]) continue;
                const int32_t e = fe[i];
                if (sel[b]) run.smooth[e] = 1;
                if (run.edgeEntry[e] >= 0) continue;
                run.edgeEntry[e] = int32_t(run.source.size());
                run.source.push_back(-1 - e);
                if (below) run.parentBelow.push_back(below->edgeEntry[feBelow[i]]);
            }
        }
    }
    std::vector<int32_t> newStart(L + 1, V);
    for (int32_t k = 0; k < L; ++k) {
        const int64_t next = int64_t(newStart[k]) + int64_t(runs[runOf[k]].source.size());
        if (next > std::numeric_limits<int32_t>::max())
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: the result would have too many vertices");
        newStart[k + 1] = int32_t(next);
    }
    const int32_t newV = newStart[L];
    if (newFaceCount > std::numeric_limits<int32_t>::max() ||
        newBundleCount > std::numeric_limits<int32_t>::max())
        throw Error(ErrorCode::InvalidArgument, "subdivide: the result would have too many faces");

    auto d = std::make_unique<MeshData>();
    d->positions.resize(newV);
    d->parent.resize(newV);
    d->layer.resize(newV);
    std::copy(m.parent.begin(), m.parent.end(), d->parent.begin());
    std::copy(m.layer.begin(), m.layer.end(), d->layer.begin());

    // Parents, layers and positions, one layer at a time through its run's refiner (layers are
    // independent, so they run in parallel; every write has a fixed place).
    tbb::parallel_for(
        tbb::blocked_range<int32_t>(0, L, 1), [&](const tbb::blocked_range<int32_t>& range) {
            std::vector<Point> src, dst;
            for (int32_t k = range.begin(); k < range.end(); ++k) {
                const Run& run = runs[runOf[k]];
                const int32_t lo = layerStart[k], hi = layerStart[k + 1];
                const int32_t n = newStart[k + 1] - newStart[k];
                for (int32_t j = 0; j < n; ++j) {
                    d->layer[newStart[k] + j] = k;
                    d->parent[newStart[k] + j] =
                        k == 0 ? -1 : newStart[k - 1] + (k > run.k0 ? j : run.parentBelow[j]);
                }
                if (!run.refiner) {
                    for (int32_t i = lo; i < hi; ++i)
                        d->positions[byLayer[i]] = m.positions[byLayer[i]];
                    continue;
                }
                const Far::TopologyLevel& base = run.refiner->GetLevel(0);
                src.resize(run.localCount);
                for (int32_t i = lo; i < hi; ++i) {
                    const int32_t v = byLayer[i];
                    if (local[v] >= 0) src[local[v]].p = m.positions[v];
                }
                dst.resize(run.refiner->GetLevel(1).GetNumVertices());
                Far::PrimvarRefinerReal<double>(*run.refiner).Interpolate(1, src, dst);
                for (int32_t i = lo; i < hi; ++i) {
                    const int32_t v = byLayer[i];
                    d->positions[v] = (all || touched[v])
                                          ? dst[base.GetVertexChildVertex(local[v])].p
                                          : m.positions[v];
                }
                for (int32_t j = 0; j < n; ++j) {
                    const int32_t s = run.source[j];
                    Vec3& out = d->positions[newStart[k] + j];
                    if (s >= 0) {
                        out = dst[s].p;
                    } else if (run.smooth[-1 - s]) {
                        out = dst[base.GetEdgeChildVertex(-1 - s)].p;
                    } else {
                        Far::ConstIndexArray ev = base.GetEdgeVertices(-1 - s);
                        out = 0.5 * (src[ev[0]].p + src[ev[1]].p);
                    }
                }
            }
        });

    // Bundles and corners; child c of a selected bundle has its layers contiguous. Output
    // places are known up front, so bundles fill in parallel.
    LevelResult r;
    r.bundleOffsets.assign(B + 1, 0);
    std::vector<int64_t> cornerStart(B + 1, 0);
    for (int32_t b = 0; b < B; ++b) {
        const int64_t layers = int64_t(m.tip[b]) + 1;
        const int32_t children = sel[b] ? (loop ? 4 : m.arity[b]) : 1;
        r.bundleOffsets[b + 1] = r.bundleOffsets[b] + children;
        cornerStart[b + 1] =
            cornerStart[b] + (sel[b] ? int64_t(children) * (loop ? 3 : 4) * layers
                                     : (int64_t(m.arity[b]) + splitCount[b]) * layers);
    }
    d->arity.resize(newBundleCount);
    d->tip.resize(newBundleCount);
    d->corners.resize(newCornerCount);
    tbb::parallel_for(
        tbb::blocked_range<int32_t>(0, B, 256), [&](const tbb::blocked_range<int32_t>& range) {
            std::vector<int32_t> ev;
            for (int32_t b = range.begin(); b < range.end(); ++b) {
                const int32_t a = m.arity[b];
                const int32_t n = m.tip[b];
                int32_t* out = d->corners.data() + cornerStart[b];
                if (sel[b]) {
                    const int32_t children = loop ? 4 : a;
                    const int32_t ca = loop ? 3 : 4;
                    for (int32_t c = 0; c < children; ++c) {
                        d->arity[r.bundleOffsets[b] + c] = ca;
                        d->tip[r.bundleOffsets[b] + c] = n;
                    }
                    ev.resize(a);
                    for (int32_t k = 0; k <= n; ++k) {
                        const int32_t fid = m.faceOffset[b] + k;
                        const Run& run = runs[runOf[k]];
                        const int32_t df = descFace[fid];
                        Far::ConstIndexArray fe = run.refiner->GetLevel(0).GetFaceEdges(df);
                        for (int32_t i = 0; i < a; ++i)
                            ev[i] = newStart[k] + run.edgeEntry[fe[i]];
                        const int32_t fp = loop ? -1 : newStart[k] + run.faceEntry[df];
                        const int32_t* f = m.face(b, k);
                        for (int32_t c = 0; c < children; ++c) {
                            int32_t* o = out + (int64_t(c) * (n + 1) + k) * ca;
                            if (loop) {
                                switch (c) {
                                case 0:
                                    o[0] = f[0];
                                    o[1] = ev[0];
                                    o[2] = ev[2];
                                    break;
                                case 1:
                                    o[0] = f[1];
                                    o[1] = ev[1];
                                    o[2] = ev[0];
                                    break;
                                case 2:
                                    o[0] = f[2];
                                    o[1] = ev[2];
                                    o[2] = ev[1];
                                    break;
                                default:
                                    o[0] = ev[0];
                                    o[1] = ev[1];
                                    o[2] = ev[2];
                                    break;
                                }
                            } else {
                                o[0] = f[c];
                                o[1] = ev[c];
                                o[2] = fp;
                                o[3] = ev[(c + a - 1) % a];
                            }
                        }
                    }
                } else {
                    d->arity[r.bundleOffsets[b]] = a + splitCount[b];
                    d->tip[r.bundleOffsets[b]] = n;
                    for (int32_t k = 0; k <= n; ++k) {
                        const int32_t* f = m.face(b, k);
                        if (splitCount[b] == 0) {
                            out = std::copy(f, f + a, out);
                            continue;
                        }
                        const Run& run = runs[runOf[k]];
                        Far::ConstIndexArray fe =
                            run.refiner->GetLevel(0).GetFaceEdges(descFace[m.faceOffset[b] + k]);
                        for (int32_t i = 0; i < a; ++i) {
                            *out++ = f[i];
                            if (split[edgeOffset[b] + i])
                                *out++ = newStart[k] + run.edgeEntry[fe[i]];
                        }
                    }
                }
            }
        });
    d->rebuildOffsets();

    r.faceMap.resize(F);
    for (int32_t b = 0; b < B; ++b) {
        const int32_t first = d->faceOffset[r.bundleOffsets[b]];
        for (int32_t k = 0; k <= m.tip[b]; ++k)
            r.faceMap[m.faceOffset[b] + k] = first + k;
    }
    r.data = std::move(d);
    return r;
}

} // namespace

EditResult subdivide(HairMesh& mesh, SubdivScheme scheme, Span<const int32_t> bundles,
                     int32_t levels, SubdivBundleMap* bundleMap)
{
    const MeshData& m0 = mesh.data();
    const int32_t B = int32_t(m0.arity.size());
    if (scheme != SubdivScheme::CatmullClark && scheme != SubdivScheme::Loop)
        throw Error(ErrorCode::InvalidArgument,
                    "subdivide: unknown scheme " + std::to_string(int(scheme)));
    if (levels < 1 || levels > 6)
        throw Error(ErrorCode::InvalidArgument,
                    "subdivide: levels must be between 1 and 6, not " + std::to_string(levels));
    if (bundles.empty()) throw Error(ErrorCode::InvalidArgument, "subdivide: no bundles selected");
    std::vector<uint8_t> sel(B, 0);
    for (int32_t b : bundles) {
        if (b < 0 || b >= B)
            throw Error(ErrorCode::InvalidArgument, "subdivide: bundle " + std::to_string(b) +
                                                        " does not exist (the mesh has " +
                                                        std::to_string(B) + " bundles)");
        if (sel[b])
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: bundle " + std::to_string(b) + " is selected twice");
        sel[b] = 1;
    }

    // Compose the levels on private copies; the mesh is replaced only at the end.
    const int32_t F0 = m0.faceOffset[B];
    std::vector<int32_t> faceMap(F0);
    for (int32_t f = 0; f < F0; ++f)
        faceMap[f] = f;
    std::vector<int32_t> bundleOffsets(B + 1);
    for (int32_t b = 0; b <= B; ++b)
        bundleOffsets[b] = b;
    std::unique_ptr<MeshData> current;
    for (int32_t level = 0; level < levels; ++level) {
        const MeshData& m = current ? *current : m0;
        LevelResult r;
        try {
            r = refineOnce(m, sel, scheme);
        } catch (const std::bad_alloc&) {
            throw Error(ErrorCode::OutOfMemory, "subdivide: out of memory for level " +
                                                    std::to_string(level + 1) + " of " +
                                                    std::to_string(levels));
        }
        for (int32_t& f : faceMap)
            f = r.faceMap[f];
        for (int32_t& o : bundleOffsets)
            o = r.bundleOffsets[o];
        // The children of selected bundles are the next level's selection.
        std::vector<uint8_t> next(r.data->arity.size(), 0);
        for (int32_t b = 0; b < int32_t(m.arity.size()); ++b)
            if (sel[b])
                for (int32_t c = r.bundleOffsets[b]; c < r.bundleOffsets[b + 1]; ++c)
                    next[c] = 1;
        sel.swap(next);
        current = std::move(r.data);
    }

    // Maps in the sense of topology.hpp: vertex ids survive, new vertices come from several
    // old ones (origin -1); a child face comes from its parent face, the first child is the one
    // the parent maps to.
    EditResult result;
    const int32_t V0 = int32_t(m0.positions.size());
    const int32_t V1 = int32_t(current->positions.size());
    const int32_t F1 = current->faceOffset.back();
    result.vertexMap.resize(V0);
    result.vertexOrigin.assign(V1, -1);
    for (int32_t v = 0; v < V0; ++v)
        result.vertexMap[v] = result.vertexOrigin[v] = v;
    result.newVertices.resize(V1 - V0);
    for (int32_t v = V0; v < V1; ++v)
        result.newVertices[v - V0] = v;
    result.faceOrigin.assign(F1, -1);
    for (int32_t b = 0; b < B; ++b)
        for (int32_t c = bundleOffsets[b]; c < bundleOffsets[b + 1]; ++c)
            for (int32_t k = 0; k <= m0.tip[b]; ++k)
                result.faceOrigin[current->faceOffset[c] + k] = m0.faceOffset[b] + k;
    std::vector<uint8_t> mappedTo(F1, 0);
    for (int32_t f : faceMap)
        mappedTo[f] = 1;
    result.newFaces.reserve(F1 - F0);
    for (int32_t f = 0; f < F1; ++f)
        if (!mappedTo[f]) result.newFaces.push_back(f);
    result.faceMap.swap(faceMap);
    current->topologyRevision = internal::newTopologyRevision();
    result.topologyRevision = current->topologyRevision;
    if (bundleMap) bundleMap->offsets.swap(bundleOffsets);
    mesh.data() = std::move(*current); // no throw from here on
    return result;
}

EditResult subdivideAll(HairMesh& mesh, SubdivScheme scheme, int32_t levels,
                        SubdivBundleMap* bundleMap)
{
    const int32_t B = int32_t(mesh.bundleCount());
    std::vector<int32_t> all(B);
    for (int32_t b = 0; b < B; ++b)
        all[b] = b;
    return subdivide(mesh, scheme, Span<const int32_t>(all.data(), all.size()), levels, bundleMap);
}

SubdivScheme parseSubdivScheme(const std::string& name)
{
    if (name == "catmull-clark" || name == "catmullclark" || name == "cc")
        return SubdivScheme::CatmullClark;
    if (name == "loop") return SubdivScheme::Loop;
    throw Error(ErrorCode::InvalidArgument,
                "unknown subdivision scheme '" + name + "' (catmull-clark or loop)");
}

} // namespace hairmesh
