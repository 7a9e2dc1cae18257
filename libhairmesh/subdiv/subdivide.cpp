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

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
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
    std::vector<int32_t> faceMap;        // old face -> new face
    std::vector<int32_t> bundleOffsets;  // old bundle b -> new bundles [o[b], o[b+1])
};

uint64_t edgeKey(int32_t a, int32_t b)
{
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// Layers that are relabelled copies of the layer below (same bundles, every vertex below with
// exactly one child) have the same refinement; one OpenSubdiv refiner serves such a run.
struct Run {
    int32_t k0 = 0, k1 = 0;  // layers k0..k1
    std::unique_ptr<Far::TopologyRefiner> refiner;
    int32_t localCount = 0;
    int32_t edgeBase = 0;    // this run's slice of edgeVertex: (k - k0) * edges + e
    int32_t edges = 0;
};

// One level of subdivision of the selected bundles of m.
LevelResult refineOnce(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t V = int32_t(m.positions.size());
    const int32_t F = m.faceOffset[B];
    const bool loop = scheme == SubdivScheme::Loop;
    bool all = true;
    for (int32_t b = 0; b < B; ++b) all = all && sel[b];
    int32_t maxTip = 0;
    for (int32_t b = 0; b < B; ++b) maxTip = std::max(maxTip, m.tip[b]);
    const int32_t L = maxTip + 1;

    // Edges to split, per bundle edge (edge i joins corners i and i+1): all edges of selected
    // bundles, and edges of other bundles that descend from the same root edges.
    std::vector<int32_t> edgeOffset(B + 1, 0);
    for (int32_t b = 0; b < B; ++b) edgeOffset[b + 1] = edgeOffset[b] + m.arity[b];
    std::vector<uint8_t> split(edgeOffset[B], all ? 1 : 0);
    std::vector<int32_t> splitCount(B, 0);
    std::vector<uint8_t> touched;  // corners of selected faces (all layers)
    std::vector<uint8_t> included(F, all ? 1 : 0);
    if (all) {
        for (int32_t b = 0; b < B; ++b) splitCount[b] = m.arity[b];
    } else {
        std::unordered_set<uint64_t> rootEdges;
        touched.assign(V, 0);
        for (int32_t b = 0; b < B; ++b) {
            if (!sel[b]) continue;
            const int32_t a = m.arity[b];
            const int32_t* f0 = m.face(b, 0);
            for (int32_t i = 0; i < a; ++i) rootEdges.insert(edgeKey(f0[i], f0[(i + 1) % a]));
            for (int64_t c = m.cornerOffset[b]; c < m.cornerOffset[b + 1]; ++c) touched[m.corners[c]] = 1;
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
                for (int32_t i = 0; i < a && !in; ++i) in = touched[f[i]] != 0;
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
                            "subdivide: bundle " + std::to_string(b) + " has faces of " + std::to_string(m.arity[b]) +
                                " corners; Loop subdivision needs triangles (use Catmull-Clark)");
            for (int32_t k = 0; k <= m.tip[b]; ++k)
                if (included[m.faceOffset[b] + k])
                    throw Error(ErrorCode::InvalidOperation,
                                "subdivide: bundle " + std::to_string(b) + " (faces of " + std::to_string(m.arity[b]) +
                                    " corners) shares a vertex with the selection on layer " + std::to_string(k) +
                                    "; Loop subdivision needs triangles around the selected bundles");
        }
    }

    // Vertices by layer (ascending ids within a layer), and which layers copy the one below.
    std::vector<int32_t> layerStart(L + 1, 0), byLayer(V);
    for (int32_t v = 0; v < V; ++v) ++layerStart[m.layer[v] + 1];
    for (int32_t k = 0; k < L; ++k) layerStart[k + 1] += layerStart[k];
    {
        std::vector<int32_t> fill(layerStart.begin(), layerStart.end() - 1);
        for (int32_t v = 0; v < V; ++v) byLayer[fill[m.layer[v]]++] = v;
    }
    std::vector<uint8_t> copiesBelow(L, 0);
    {
        std::vector<int32_t> children(V, 0);
        for (int32_t v = 0; v < V; ++v)
            if (m.parent[v] >= 0) ++children[m.parent[v]];
        std::vector<uint8_t> onlyChildren(L, 1), endsHere(L, 0);
        for (int32_t v = 0; v < V; ++v)
            if (children[v] != 1) onlyChildren[m.layer[v]] = 0;
        for (int32_t b = 0; b < B; ++b) endsHere[m.tip[b]] = 1;
        for (int32_t k = 1; k < L; ++k)
            copiesBelow[k] = onlyChildren[k - 1] && !endsHere[k - 1] &&
                             layerStart[k + 1] - layerStart[k] == layerStart[k] - layerStart[k - 1];
        if (!all)
            for (int32_t b = 0; b < B; ++b)
                for (int32_t k = 1; k <= m.tip[b]; ++k)
                    if (included[m.faceOffset[b] + k] != included[m.faceOffset[b] + k - 1]) copiesBelow[k] = 0;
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
    int32_t edgeTotal = 0;
    for (Run& run : runs) {
        const int32_t k0 = run.k0;
        vertsPerFace.clear();
        faceVerts.clear();
        for (int32_t b = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i) local[f[i]] = 0;
        }
        for (int32_t j = layerStart[k0]; j < layerStart[k0 + 1]; ++j) {
            const int32_t v = byLayer[j];
            if (local[v] < 0) continue;
            local[v] = run.localCount++;
        }
        for (int32_t b = 0; b < B; ++b) {
            if (m.tip[b] < k0 || !included[m.faceOffset[b] + k0]) continue;
            const int32_t df = int32_t(vertsPerFace.size());
            for (int32_t k = k0; k <= std::min(run.k1, m.tip[b]); ++k) descFace[m.faceOffset[b] + k] = df;
            vertsPerFace.push_back(m.arity[b]);
            const int32_t* f = m.face(b, k0);
            for (int32_t i = 0; i < m.arity[b]; ++i) faceVerts.push_back(local[f[i]]);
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
                    throw Error(ErrorCode::InvalidArgument,
                                "subdivide: vertex " + std::to_string(v) + " has a non-finite position");
            }
        if (vertsPerFace.empty()) continue;  // nothing of this run is refined
        Far::TopologyDescriptor desc;
        desc.numVertices = run.localCount;
        desc.numFaces = int(vertsPerFace.size());
        desc.numVertsPerFace = vertsPerFace.data();
        desc.vertIndicesPerFace = faceVerts.data();
        run.refiner.reset(Factory::Create(desc, options));
        if (!run.refiner)
            throw Error(ErrorCode::InvalidOperation, "subdivide: OpenSubdiv refused the topology of layer " +
                                                         std::to_string(k0));
        run.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
        run.edges = run.refiner->GetLevel(0).GetNumEdges();
        run.edgeBase = edgeTotal;
        const int64_t total = int64_t(edgeTotal) + int64_t(run.k1 - k0 + 1) * run.edges;
        if (total > std::numeric_limits<int32_t>::max())
            throw Error(ErrorCode::InvalidArgument, "subdivide: the result would have too many vertices");
        edgeTotal = int32_t(total);
    }

    // Size of the result, checked before anything large is allocated.
    int64_t newCornerCount = 0, newBundleCount = 0;
    for (int32_t b = 0; b < B; ++b) {
        const int64_t layers = int64_t(m.tip[b]) + 1;
        if (sel[b]) {
            const int64_t children = loop ? 4 : m.arity[b];
            newBundleCount += children;
            newCornerCount += children * (loop ? 3 : 4) * layers;
        } else {
            newBundleCount += 1;
            newCornerCount += (int64_t(m.arity[b]) + splitCount[b]) * layers;
        }
    }

    // New vertices, layer by layer: face points and split-edge points in bundle order.
    std::vector<int32_t> edgeVertex(edgeTotal, -1);
    std::vector<uint8_t> edgeSmooth(edgeTotal, 0);  // used by a selected face: smoothed point
    std::vector<int32_t> facePoint(loop ? 0 : F, -1);
    std::vector<int32_t> newParent, newSource;  // source: run child vertex, or -1 - run edge
    std::vector<int32_t> newStart(L + 1, V);
    std::vector<int32_t> active;
    for (int32_t b = 0; b < B; ++b)
        if (splitCount[b] > 0) active.push_back(b);
    for (int32_t k = 0; k < L; ++k) {
        const Run& run = runs[runOf[k]];
        newStart[k] = V + int32_t(newParent.size());
        if (!run.refiner) continue;
        const Far::TopologyLevel& base = run.refiner->GetLevel(0);
        const int32_t slice = run.edgeBase + (k - run.k0) * run.edges;
        const Run* below = k > 0 ? &runs[runOf[k - 1]] : nullptr;
        const int32_t sliceBelow = below ? below->edgeBase + (k - 1 - below->k0) * below->edges : 0;
        const bool sameRun = below == &run;
        for (int32_t b : active) {
            if (m.tip[b] < k) continue;
            const int32_t fid = m.faceOffset[b] + k;
            const int32_t df = descFace[fid];
            Far::ConstIndexArray fe = base.GetFaceEdges(df);
            Far::ConstIndexArray feBelow = fe;
            if (k > 0 && !sameRun) feBelow = below->refiner->GetLevel(0).GetFaceEdges(descFace[fid - 1]);
            if (sel[b] && !loop) {
                facePoint[fid] = V + int32_t(newParent.size());
                newParent.push_back(k > 0 ? facePoint[fid - 1] : -1);
                newSource.push_back(base.GetFaceChildVertex(df));
            }
            for (int32_t i = 0; i < m.arity[b]; ++i) {
                if (!split[edgeOffset[b] + i]) continue;
                const int32_t e = slice + fe[i];
                if (sel[b]) edgeSmooth[e] = 1;
                if (edgeVertex[e] >= 0) continue;
                edgeVertex[e] = V + int32_t(newParent.size());
                newParent.push_back(k > 0 ? edgeVertex[sliceBelow + feBelow[i]] : -1);
                newSource.push_back(-1 - fe[i]);
            }
        }
    }
    newStart[L] = V + int32_t(newParent.size());
    const int64_t newVertexCount = V + int64_t(newParent.size());
    if (newVertexCount > std::numeric_limits<int32_t>::max() || newCornerCount > (int64_t(1) << 40) ||
        newBundleCount > std::numeric_limits<int32_t>::max())
        throw Error(ErrorCode::InvalidArgument, "subdivide: the result would have too many vertices or faces");

    auto d = std::make_unique<MeshData>();
    const int32_t newV = int32_t(newVertexCount);
    d->positions.resize(newV);
    d->parent.resize(newV);
    d->layer.resize(newV);
    std::copy(m.parent.begin(), m.parent.end(), d->parent.begin());
    std::copy(m.layer.begin(), m.layer.end(), d->layer.begin());
    std::copy(newParent.begin(), newParent.end(), d->parent.begin() + V);
    for (int32_t k = 0; k < L; ++k) std::fill(d->layer.begin() + newStart[k], d->layer.begin() + newStart[k + 1], k);

    // Positions, one layer at a time through its run's refiner.
    std::vector<Point> src, dst;
    for (int32_t k = 0; k < L; ++k) {
        const Run& run = runs[runOf[k]];
        const int32_t lo = layerStart[k], hi = layerStart[k + 1];
        if (!run.refiner) {
            for (int32_t j = lo; j < hi; ++j) d->positions[byLayer[j]] = m.positions[byLayer[j]];
            continue;
        }
        const Far::TopologyLevel& base = run.refiner->GetLevel(0);
        const int32_t slice = run.edgeBase + (k - run.k0) * run.edges;
        src.resize(run.localCount);
        for (int32_t j = lo; j < hi; ++j) {
            const int32_t v = byLayer[j];
            if (local[v] >= 0) src[local[v]].p = m.positions[v];
        }
        dst.resize(run.refiner->GetLevel(1).GetNumVertices());
        Far::PrimvarRefinerReal<double>(*run.refiner).Interpolate(1, src, dst);
        for (int32_t j = lo; j < hi; ++j) {
            const int32_t v = byLayer[j];
            d->positions[v] = (all || touched[v]) ? dst[base.GetVertexChildVertex(local[v])].p : m.positions[v];
        }
        for (int32_t v = newStart[k]; v < newStart[k + 1]; ++v) {
            const int32_t s = newSource[v - V];
            Vec3& out = d->positions[v];
            if (s >= 0) {
                out = dst[s].p;
            } else if (edgeSmooth[slice - 1 - s]) {
                out = dst[base.GetEdgeChildVertex(-1 - s)].p;
            } else {
                Far::ConstIndexArray ev = base.GetEdgeVertices(-1 - s);
                out = 0.5 * (src[ev[0]].p + src[ev[1]].p);
            }
        }
    }

    // Bundles and corners. Child c of a selected bundle has its layers contiguous.
    LevelResult r;
    r.bundleOffsets.assign(B + 1, 0);
    d->arity.reserve(newBundleCount);
    d->tip.reserve(newBundleCount);
    d->corners.resize(newCornerCount);
    int32_t* out = d->corners.data();
    std::vector<int32_t> ev;
    for (int32_t b = 0; b < B; ++b) {
        const int32_t a = m.arity[b];
        const int32_t n = m.tip[b];
        if (sel[b]) {
            const int32_t children = loop ? 4 : a;
            const int32_t ca = loop ? 3 : 4;
            r.bundleOffsets[b + 1] = r.bundleOffsets[b] + children;
            for (int32_t c = 0; c < children; ++c) {
                d->arity.push_back(ca);
                d->tip.push_back(n);
            }
            ev.resize(a);
            for (int32_t k = 0; k <= n; ++k) {
                const int32_t fid = m.faceOffset[b] + k;
                const Run& run = runs[runOf[k]];
                const int32_t slice = run.edgeBase + (k - run.k0) * run.edges;
                Far::ConstIndexArray fe = run.refiner->GetLevel(0).GetFaceEdges(descFace[fid]);
                for (int32_t i = 0; i < a; ++i) ev[i] = edgeVertex[slice + fe[i]];
                const int32_t* f = m.face(b, k);
                for (int32_t c = 0; c < children; ++c) {
                    int32_t* o = out + (int64_t(c) * (n + 1) + k) * ca;
                    if (loop) {
                        switch (c) {
                        case 0: o[0] = f[0]; o[1] = ev[0]; o[2] = ev[2]; break;
                        case 1: o[0] = f[1]; o[1] = ev[1]; o[2] = ev[0]; break;
                        case 2: o[0] = f[2]; o[1] = ev[2]; o[2] = ev[1]; break;
                        default: o[0] = ev[0]; o[1] = ev[1]; o[2] = ev[2]; break;
                        }
                    } else {
                        o[0] = f[c];
                        o[1] = ev[c];
                        o[2] = facePoint[fid];
                        o[3] = ev[(c + a - 1) % a];
                    }
                }
            }
            out += int64_t(children) * (n + 1) * ca;
        } else {
            r.bundleOffsets[b + 1] = r.bundleOffsets[b] + 1;
            d->arity.push_back(a + splitCount[b]);
            d->tip.push_back(n);
            for (int32_t k = 0; k <= n; ++k) {
                const int32_t fid = m.faceOffset[b] + k;
                const int32_t* f = m.face(b, k);
                if (splitCount[b] == 0) {
                    out = std::copy(f, f + a, out);
                    continue;
                }
                const Run& run = runs[runOf[k]];
                const int32_t slice = run.edgeBase + (k - run.k0) * run.edges;
                Far::ConstIndexArray fe = run.refiner->GetLevel(0).GetFaceEdges(descFace[fid]);
                for (int32_t i = 0; i < a; ++i) {
                    *out++ = f[i];
                    if (split[edgeOffset[b] + i]) *out++ = edgeVertex[slice + fe[i]];
                }
            }
        }
    }
    d->rebuildOffsets();

    r.faceMap.resize(F);
    for (int32_t b = 0; b < B; ++b) {
        const int32_t first = d->faceOffset[r.bundleOffsets[b]];
        for (int32_t k = 0; k <= m.tip[b]; ++k) r.faceMap[m.faceOffset[b] + k] = first + k;
    }
    r.data = std::move(d);
    return r;
}

} // namespace

EditResult subdivide(HairMesh& mesh, SubdivScheme scheme, Span<const int32_t> bundles, int32_t levels,
                     SubdivBundleMap* bundleMap)
{
    const MeshData& m0 = mesh.data();
    const int32_t B = int32_t(m0.arity.size());
    if (scheme != SubdivScheme::CatmullClark && scheme != SubdivScheme::Loop)
        throw Error(ErrorCode::InvalidArgument, "subdivide: unknown scheme " + std::to_string(int(scheme)));
    if (levels < 1 || levels > 6)
        throw Error(ErrorCode::InvalidArgument,
                    "subdivide: levels must be between 1 and 6, not " + std::to_string(levels));
    if (bundles.empty()) throw Error(ErrorCode::InvalidArgument, "subdivide: no bundles selected");
    std::vector<uint8_t> sel(B, 0);
    for (int32_t b : bundles) {
        if (b < 0 || b >= B)
            throw Error(ErrorCode::InvalidArgument, "subdivide: bundle " + std::to_string(b) +
                                                        " does not exist (the mesh has " + std::to_string(B) +
                                                        " bundles)");
        if (sel[b]) throw Error(ErrorCode::InvalidArgument, "subdivide: bundle " + std::to_string(b) + " is selected twice");
        sel[b] = 1;
    }

    // Compose the levels on private copies; the mesh is replaced only at the end.
    const int32_t F0 = m0.faceOffset[B];
    std::vector<int32_t> faceMap(F0);
    for (int32_t f = 0; f < F0; ++f) faceMap[f] = f;
    std::vector<int32_t> bundleOffsets(B + 1);
    for (int32_t b = 0; b <= B; ++b) bundleOffsets[b] = b;
    std::unique_ptr<MeshData> current;
    for (int32_t level = 0; level < levels; ++level) {
        const MeshData& m = current ? *current : m0;
        LevelResult r = refineOnce(m, sel, scheme);
        for (int32_t& f : faceMap) f = r.faceMap[f];
        for (int32_t& o : bundleOffsets) o = r.bundleOffsets[o];
        // The children of selected bundles are the next level's selection.
        std::vector<uint8_t> next(r.data->arity.size(), 0);
        for (int32_t b = 0; b < int32_t(m.arity.size()); ++b)
            if (sel[b])
                for (int32_t c = r.bundleOffsets[b]; c < r.bundleOffsets[b + 1]; ++c) next[c] = 1;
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
    for (int32_t v = 0; v < V0; ++v) result.vertexMap[v] = result.vertexOrigin[v] = v;
    for (int32_t v = V0; v < V1; ++v) result.newVertices.push_back(v);
    result.faceOrigin.assign(F1, -1);
    for (int32_t b = 0; b < B; ++b)
        for (int32_t c = bundleOffsets[b]; c < bundleOffsets[b + 1]; ++c)
            for (int32_t k = 0; k <= m0.tip[b]; ++k)
                result.faceOrigin[current->faceOffset[c] + k] = m0.faceOffset[b] + k;
    std::vector<uint8_t> mappedTo(F1, 0);
    for (int32_t f : faceMap) mappedTo[f] = 1;
    for (int32_t f = 0; f < F1; ++f)
        if (!mappedTo[f]) result.newFaces.push_back(f);
    result.faceMap.swap(faceMap);
    current->topologyRevision = internal::newTopologyRevision();
    result.topologyRevision = current->topologyRevision;
    if (bundleMap) bundleMap->offsets.swap(bundleOffsets);
    mesh.data() = std::move(*current);  // no throw from here on
    return result;
}

EditResult subdivideAll(HairMesh& mesh, SubdivScheme scheme, int32_t levels, SubdivBundleMap* bundleMap)
{
    const int32_t B = int32_t(mesh.bundleCount());
    std::vector<int32_t> all(B);
    for (int32_t b = 0; b < B; ++b) all[b] = b;
    return subdivide(mesh, scheme, Span<const int32_t>(all.data(), all.size()), levels, bundleMap);
}

SubdivScheme parseSubdivScheme(const std::string& name)
{
    if (name == "catmull-clark" || name == "catmullclark" || name == "cc") return SubdivScheme::CatmullClark;
    if (name == "loop") return SubdivScheme::Loop;
    throw Error(ErrorCode::InvalidArgument, "unknown subdivision scheme '" + name + "' (catmull-clark or loop)");
}

} // namespace hairmesh
