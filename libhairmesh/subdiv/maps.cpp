// SPDX-License-Identifier: Apache-2.0
// The maps of one subdivide() call (maps.hpp).
#include "subdiv/maps.hpp"

#include "subdiv/memory.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>

namespace hairmesh {
namespace internal {
namespace subdiv {

ComposedMaps::ComposedMaps(const MeshData& m0)
{
    const int32_t B = int32_t(m0.arity.size());
    const int32_t F0 = m0.faceOffset[B];
    faceMap.resize(F0);
    for (int32_t f = 0; f < F0; ++f)
        faceMap[f] = f;
    bundleOffsets.resize(std::size_t(B) + 1);
    for (int32_t b = 0; b <= B; ++b)
        bundleOffsets[b] = b;
}

void ComposedMaps::follow(const LevelResult& r, const std::vector<uint8_t>& sel,
                          std::vector<uint8_t>& next)
{
    for (int32_t& f : faceMap)
        f = r.faceMap[f];
    for (int32_t& o : bundleOffsets)
        o = r.bundleOffsets[o];
    next.assign(r.data->arity.size(), 0);
    for (int32_t b = 0; b + 1 < int32_t(r.bundleOffsets.size()); ++b)
        if (sel[b])
            for (int32_t c = r.bundleOffsets[b]; c < r.bundleOffsets[b + 1]; ++c)
                next[c] = 1;
}

void buildEditResult(EditResult& result, const MeshData& m0, const LevelResult& last,
                     const std::vector<int32_t>& bundleOffsets)
{
    const MeshData& d = *last.data;
    const int32_t B = int32_t(m0.arity.size());
    const int32_t V0 = int32_t(m0.positions.size());
    const int32_t V1 = last.vertexCount;
    const int32_t F0 = m0.faceOffset[B];
    const int32_t F1 = d.faceOffset.back();
    // Reserved together (memory.hpp), filled in parallel.
    result.vertexMap.reserve(std::size_t(V0));
    result.vertexOrigin.reserve(std::size_t(V1));
    result.newVertices.reserve(std::size_t(V1 - V0));
    result.faceOrigin.reserve(std::size_t(F1));
    result.newFaces.reserve(std::size_t(F1 - F0));
    adviseHugePages({extentOf(result.vertexMap), extentOf(result.vertexOrigin),
                     extentOf(result.newVertices), extentOf(result.faceOrigin),
                     extentOf(result.newFaces)});
    auto sized = [](std::vector<int32_t>& v, int64_t n) {
        v.resize(std::size_t(n));
        return v.data();
    };
    tbb::parallel_invoke(
        [&] {
            int32_t* o = sized(result.vertexMap, V0);
            for (int32_t v = 0; v < V0; ++v)
                o[v] = v;
        },
        [&] {
            int32_t* o = sized(result.vertexOrigin, V1);
            for (int32_t v = 0; v < V0; ++v)
                o[v] = v;
            std::fill(o + V0, o + V1, -1);
        },
        [&] {
            int32_t* o = sized(result.newVertices, V1 - V0);
            for (int32_t v = V0; v < V1; ++v)
                o[v - V0] = v;
        },
        [&] {
            int32_t* o = sized(result.faceOrigin, F1);
            for (int32_t b = 0; b < B; ++b)
                for (int32_t c = bundleOffsets[b]; c < bundleOffsets[b + 1]; ++c)
                    for (int32_t k = 0; k <= m0.tip[b]; ++k)
                        *o++ = m0.faceOffset[b] + k;
        },
        [&] {
            // Every child but the first of a bundle is new (faceMap sends to the first).
            int32_t* o = sized(result.newFaces, F1 - F0);
            for (int32_t b = 0; b < B; ++b)
                for (int32_t f = d.faceOffset[bundleOffsets[b] + 1];
                     f < d.faceOffset[bundleOffsets[b + 1]]; ++f)
                    *o++ = f;
        });
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
