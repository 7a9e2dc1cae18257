// SPDX-License-Identifier: Apache-2.0
// Numbering the new vertices of one level (numbering.hpp).
#include "subdiv/numbering.hpp"

#include <algorithm>
#include <limits>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

// The split corners of a run's first layer (face corner i stands for edge i) in numbering
// order, with their end vertices (local indices, lower first).
struct SplitCorners {
    std::vector<int32_t> corner, lo, hi;
};

SplitCorners splitCorners(const Run& run, const MeshData& m, const Selection& s,
                          const std::vector<int32_t>& descFace)
{
    SplitCorners r;
    r.corner.reserve(run.faceVerts.size());
    r.lo.reserve(run.faceVerts.size());
    r.hi.reserve(run.faceVerts.size());
    for (int32_t b : s.active) {
        if (m.tip[b] < run.k0) continue;
        const int32_t df = descFace[m.faceOffset[b] + run.k0];
        const int32_t a = m.arity[b];
        const int32_t* fv = run.faceVerts.data() + run.faceStart[df];
        for (int32_t i = 0; i < a; ++i) {
            if (!s.split[s.edgeOffset[b] + i]) continue;
            const int32_t u = fv[i], w = fv[i + 1 == a ? 0 : i + 1];
            r.corner.push_back(run.faceStart[df] + i);
            r.lo.push_back(std::min(u, w));
            r.hi.push_back(std::max(u, w));
        }
    }
    return r;
}

// first[e]: the first split corner with e's end vertices (buckets by the lower vertex, in
// numbering order, so the first match in e's bucket is that corner; buckets hold a vertex's
// edges, a handful).
std::vector<int32_t> firstOfEdge(const SplitCorners& c, std::size_t vertexCount)
{
    const int32_t E = int32_t(c.corner.size());
    std::vector<int32_t> bucketStart(vertexCount + 1, 0), bucket(E), first(E);
    for (int32_t e = 0; e < E; ++e)
        ++bucketStart[c.lo[e] + 1];
    for (std::size_t l = 0; l + 1 < bucketStart.size(); ++l)
        bucketStart[l + 1] += bucketStart[l];
    {
        std::vector<int32_t> fill(bucketStart.begin(), bucketStart.end() - 1);
        for (int32_t e = 0; e < E; ++e)
            bucket[fill[c.lo[e]]++] = e;
    }
    for (int32_t e = 0; e < E; ++e) {
        const int32_t* q = bucket.data() + bucketStart[c.lo[e]];
        while (c.hi[*q] != c.hi[e]) // stops at e itself at the latest
            ++q;
        first[e] = *q;
    }
    return first;
}

} // namespace

void numberEntries(Run& run, const Run* below, const MeshData& m, const std::vector<uint8_t>& sel,
                   const Selection& s, const std::vector<int32_t>& descFace, bool loop)
{
    const int32_t k0 = run.k0;
    run.faceEntry.assign(run.vertsPerFace.size(), -1);
    run.edgeEntry.assign(run.faceVerts.size(), -1);
    const SplitCorners corners = splitCorners(run, m, s, descFace);
    const std::vector<int32_t> first = firstOfEdge(corners, run.localVertex.size());
    const std::size_t entries = run.vertsPerFace.size() + corners.corner.size();
    run.entryBundle.reserve(entries);
    run.entryEdge.reserve(entries);
    run.entrySmooth.reserve(entries);
    if (below) run.parentBelow.reserve(entries);

    int32_t e = 0;
    for (int32_t b : s.active) {
        if (m.tip[b] < k0) continue;
        const int32_t df = descFace[m.faceOffset[b] + k0];
        const int32_t dfBelow = below ? descFace[m.faceOffset[b] + below->k0] : -1;
        if (sel[b] && !loop) {
            run.faceEntry[df] = int32_t(run.entryBundle.size());
            run.entryBundle.push_back(b);
            run.entryEdge.push_back(-1);
            run.entrySmooth.push_back(1);
            if (below) run.parentBelow.push_back(below->faceEntry[dfBelow]);
        }
        for (int32_t i = 0; i < m.arity[b]; ++i) {
            if (!s.split[s.edgeOffset[b] + i]) continue;
            int32_t j;
            if (first[e] == e) {
                j = int32_t(run.entryBundle.size());
                run.entryBundle.push_back(b);
                run.entryEdge.push_back(i);
                run.entrySmooth.push_back(0);
                if (below)
                    run.parentBelow.push_back(below->edgeEntry[below->faceStart[dfBelow] + i]);
            } else {
                j = run.edgeEntry[corners.corner[first[e]]];
            }
            run.edgeEntry[run.faceStart[df] + i] = j;
            if (sel[b]) run.entrySmooth[j] = 1;
            ++e;
        }
    }
}

Numbering numberLayers(const MeshData& m, const std::vector<uint8_t>& sel, const Selection& s,
                       const Runs& runs, const std::vector<int32_t>& runOf, bool loop)
{
    const int32_t B = int32_t(m.arity.size());
    const int32_t L = int32_t(runOf.size());
    Numbering n;
    int64_t faceCount = 0;
    for (int32_t b = 0; b < B; ++b) {
        const int64_t layers = int64_t(m.tip[b]) + 1;
        if (sel[b]) {
            const int64_t children = loop ? 4 : m.arity[b];
            n.bundleCount += children;
            faceCount += children * layers;
            n.cornerCount += children * (loop ? 3 : 4) * layers;
        } else {
            n.bundleCount += 1;
            faceCount += layers;
            n.cornerCount += (int64_t(m.arity[b]) + s.splitCount[b]) * layers;
        }
    }
    n.newStart.assign(L + 1, int32_t(m.positions.size()));
    for (int32_t k = 0; k < L; ++k) {
        const int64_t next = int64_t(n.newStart[k]) + int64_t(runs[runOf[k]].entryBundle.size());
        if (next > std::numeric_limits<int32_t>::max())
            throw Error(ErrorCode::InvalidArgument,
                        "subdivide: the result would have too many vertices");
        n.newStart[k + 1] = int32_t(next);
    }
    n.vertexCount = n.newStart[L];
    if (faceCount > std::numeric_limits<int32_t>::max() ||
        n.bundleCount > std::numeric_limits<int32_t>::max())
        throw Error(ErrorCode::InvalidArgument, "subdivide: the result would have too many faces");
    return n;
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
