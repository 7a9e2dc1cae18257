// SPDX-License-Identifier: Apache-2.0
// Catmull-Clark and Loop subdivision of bundles (subdiv.hpp; rules in docs/subdivision.md): the
// public entry points. One level is subdiv/level.cpp; its stages live by concern in runs.cpp
// (what is refined, layers grouped into runs), base_topology.cpp and refiner.cpp (OpenSubdiv's
// refiner), numbering.cpp (ids of the new vertices), assemble.cpp (the new topology),
// interpolate.cpp and positions.cpp (positions, several layers per Interpolate call) and maps.cpp
// (EditResult).
#include "core/mesh_data.hpp"
#include "subdiv/level.hpp"
#include "subdiv/maps.hpp"

#include <hairmesh/subdiv.hpp>
#include <hairmesh/threads.hpp>

#include <cmath>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace hairmesh {

using internal::MeshData;
namespace subdiv = internal::subdiv;

namespace {

// About the memory of the last level: each level turns a selected face of n corners into n
// quads (Catmull-Clark) or a triangle into 4 (Loop), so the selected corners grow 4 times a
// level, with about one new vertex per 4 corners; per vertex its position, parent and layer
// and the composed maps, per corner its id and map entries; two levels are alive at once.
double subdivisionBytes(const MeshData& m, const std::vector<uint8_t>& sel, int32_t levels)
{
    double selected = 0.0;
    for (std::size_t b = 0; b < sel.size(); ++b)
        if (sel[b]) selected += double(m.cornerOffset[b + 1] - m.cornerOffset[b]);
    const double growth = std::pow(4.0, double(levels)) - 1.0;
    const double corners = double(m.corners.size()) + selected * growth;
    const double vertices = double(m.positions.size()) + selected * growth / 4.0;
    return 2.0 * (vertices * 48.0 + corners * 16.0);
}

} // namespace

EditResult subdivide(HairMesh& mesh, SubdivScheme scheme, Span<const int32_t> bundles,
                     int32_t levels, SubdivBundleMap* bundleMap)
{
    const MeshData& m0 = internal::meshData(mesh);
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

    checkMemory(subdivisionBytes(m0, sel, levels),
                "subdivide: " + std::to_string(levels) + " levels of " +
                    std::to_string(bundles.size()) + " bundles");

    // Compose the levels on private copies; the mesh is replaced only at the end. The maps are
    // composed (and, after the last level, the EditResult built) while OpenSubdiv refines.
    subdiv::ComposedMaps maps(m0);
    EditResult result;
    std::unique_ptr<MeshData> current;
    for (int32_t level = 0; level < levels; ++level) {
        const MeshData& m = current ? *current : m0;
        std::vector<uint8_t> next;
        auto alongside = [&](const subdiv::LevelResult& r) {
            maps.follow(r, sel, next);
            if (level + 1 == levels) subdiv::buildEditResult(result, m0, r, maps.bundleOffsets);
        };
        subdiv::LevelResult r;
        try {
            r = subdiv::refineLevel(m, sel, scheme, alongside);
        } catch (const std::bad_alloc&) {
            throw Error(ErrorCode::OutOfMemory, "subdivide: out of memory for level " +
                                                    std::to_string(level + 1) + " of " +
                                                    std::to_string(levels));
        }
        sel.swap(next);
        current = std::move(r.data);
    }

    // Each new bundle keeps the group of the bundle it was refined from.
    std::vector<int32_t> oldBundleOf(current->arity.size(), -1);
    for (int32_t b = 0; b < B; ++b)
        for (int32_t c = maps.bundleOffsets[b]; c < maps.bundleOffsets[b + 1]; ++c)
            oldBundleOf[c] = b;
    internal::carryGroups(*current, m0, nullptr, &oldBundleOf);
    result.faceMap.swap(maps.faceMap);
    current->topologyRevision = internal::newTopologyRevision();
    result.topologyRevision = current->topologyRevision;
    if (bundleMap) bundleMap->offsets.swap(maps.bundleOffsets);
    internal::meshData(mesh) = std::move(*current); // no throw from here on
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
