// SPDX-License-Identifier: Apache-2.0
// The new hair mesh's topology (assemble.hpp).
#include "subdiv/assemble.hpp"

#include "subdiv/memory.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

// The children of a selected bundle b, child c with its layers contiguous. Catmull-Clark:
// (c_c, E(c,c+1), F, E(c-1,c)); Loop: (c0,E01,E20), (c1,E12,E01), (c2,E20,E12), (E01,E12,E20).
void selectedCorners(const LevelContext& c, int32_t b, int32_t* out)
{
    const MeshData& m = c.m;
    const int32_t a = m.arity[b];
    const int32_t n = m.tip[b];
    const int32_t corners = c.loop ? 3 : 4;
    const int64_t childStride = int64_t(n + 1) * corners;
    for (int32_t k = 0; k <= n; ++k) {
        const Run& run = c.runs[c.runOf[k]];
        const int32_t df = c.descFace[m.faceOffset[b] + run.k0];
        const int32_t* ee = run.edgeEntry.data() + run.faceStart[df];
        const int32_t* f = m.face(b, k);
        const int32_t base = c.numbering.newStart[k];
        int32_t* o = out + int64_t(k) * corners;
        if (!c.loop) {
            const int32_t fp = base + run.faceEntry[df];
            int32_t prev = base + ee[a - 1];
            for (int32_t i = 0; i < a; ++i, o += childStride) {
                const int32_t next = base + ee[i];
                o[0] = f[i];
                o[1] = next;
                o[2] = fp;
                o[3] = prev;
                prev = next;
            }
            continue;
        }
        const int32_t e01 = base + ee[0], e12 = base + ee[1], e20 = base + ee[2];
        const int32_t tri[4][3] = {
            {f[0], e01, e20}, {f[1], e12, e01}, {f[2], e20, e12}, {e01, e12, e20}};
        for (int32_t t = 0; t < 4; ++t, o += childStride)
            std::copy(tri[t], tri[t] + 3, o);
    }
}

// An unselected bundle keeps one face per layer, with the new vertices of its split edges.
void keptCorners(const LevelContext& c, int32_t b, int32_t* out)
{
    const MeshData& m = c.m;
    const int32_t a = m.arity[b];
    for (int32_t k = 0; k <= m.tip[b]; ++k) {
        const int32_t* f = m.face(b, k);
        if (c.s.splitCount[b] == 0) {
            out = std::copy(f, f + a, out);
            continue;
        }
        const Run& run = c.runs[c.runOf[k]];
        const int32_t df = c.descFace[m.faceOffset[b] + run.k0];
        const int32_t* ee = run.edgeEntry.data() + run.faceStart[df];
        for (int32_t i = 0; i < a; ++i) {
            *out++ = f[i];
            if (c.s.split[c.s.edgeOffset[b] + i]) *out++ = c.numbering.newStart[k] + ee[i];
        }
    }
}

} // namespace

void reserveVertexAndCornerArrays(const Numbering& n, MeshData& d)
{
    d.positions.reserve(std::size_t(n.vertexCount));
    d.parent.reserve(std::size_t(n.vertexCount));
    d.layer.reserve(std::size_t(n.vertexCount));
    d.corners.reserve(std::size_t(n.cornerCount));
    adviseHugePages(
        {extentOf(d.positions), extentOf(d.parent), extentOf(d.layer), extentOf(d.corners)});
}

void fillParents(const LevelContext& c, MeshData& d)
{
    const std::vector<int32_t>& newStart = c.numbering.newStart;
    d.parent.resize(std::size_t(c.numbering.vertexCount));
    int32_t* parent = d.parent.data();
    std::copy(c.m.parent.begin(), c.m.parent.end(), parent);
    for (int32_t k = 0; k < int32_t(c.runOf.size()); ++k) {
        const Run& run = c.runs[c.runOf[k]];
        int32_t* o = parent + newStart[k];
        const int32_t n = newStart[k + 1] - newStart[k];
        if (k == 0)
            std::fill(o, o + n, -1);
        else if (k > run.k0)
            for (int32_t j = 0; j < n; ++j)
                o[j] = newStart[k - 1] + j;
        else
            for (int32_t j = 0; j < n; ++j)
                o[j] = newStart[k - 1] + run.parentBelow[j];
    }
}

void fillLayers(const LevelContext& c, MeshData& d)
{
    const std::vector<int32_t>& newStart = c.numbering.newStart;
    d.layer.resize(std::size_t(c.numbering.vertexCount));
    int32_t* layer = d.layer.data();
    std::copy(c.m.layer.begin(), c.m.layer.end(), layer);
    for (int32_t k = 0; k < int32_t(c.runOf.size()); ++k)
        std::fill(layer + newStart[k], layer + newStart[k + 1], k);
}

void fillBundles(const LevelContext& c, MeshData& d, std::vector<int32_t>& bundleOffsets,
                 std::vector<int32_t>& faceMap)
{
    const MeshData& m = c.m;
    const int32_t B = int32_t(m.arity.size());
    // Output places are known up front, so bundles fill in parallel.
    bundleOffsets.assign(B + 1, 0);
    std::vector<int64_t> cornerStart(B + 1, 0);
    for (int32_t b = 0; b < B; ++b) {
        const int64_t layers = int64_t(m.tip[b]) + 1;
        const int32_t children = c.sel[b] ? (c.loop ? 4 : m.arity[b]) : 1;
        bundleOffsets[b + 1] = bundleOffsets[b] + children;
        cornerStart[b + 1] =
            cornerStart[b] + (c.sel[b] ? int64_t(children) * (c.loop ? 3 : 4) * layers
                                       : (int64_t(m.arity[b]) + c.s.splitCount[b]) * layers);
    }
    d.arity.resize(c.numbering.bundleCount);
    d.tip.resize(c.numbering.bundleCount);
    d.corners.resize(std::size_t(c.numbering.cornerCount));
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, B, 256),
                      [&](const tbb::blocked_range<int32_t>& range) {
                          for (int32_t b = range.begin(); b < range.end(); ++b) {
                              int32_t* out = d.corners.data() + cornerStart[b];
                              if (c.sel[b]) {
                                  const int32_t children = c.loop ? 4 : m.arity[b];
                                  for (int32_t i = 0; i < children; ++i) {
                                      d.arity[bundleOffsets[b] + i] = c.loop ? 3 : 4;
                                      d.tip[bundleOffsets[b] + i] = m.tip[b];
                                  }
                                  selectedCorners(c, b, out);
                              } else {
                                  d.arity[bundleOffsets[b]] = m.arity[b] + c.s.splitCount[b];
                                  d.tip[bundleOffsets[b]] = m.tip[b];
                                  keptCorners(c, b, out);
                              }
                          }
                      });
    d.rebuildOffsets();
    faceMap.resize(m.faceOffset[B]);
    for (int32_t b = 0; b < B; ++b) {
        const int32_t first = d.faceOffset[bundleOffsets[b]];
        for (int32_t k = 0; k <= m.tip[b]; ++k)
            faceMap[m.faceOffset[b] + k] = first + k;
    }
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
