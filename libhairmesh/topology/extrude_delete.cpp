// SPDX-License-Identifier: Apache-2.0
// Face Extrude (as an EditResult) and Face Delete (paper 3.2).
#include "topology/topo_internal.hpp"

#include <algorithm>

namespace hairmesh {

using internal::MeshData;
using namespace internal::topo;

EditResult faceExtrude(HairMesh& mesh, Span<const int32_t> tipFaces, const ExtrudeOptions& options)
{
    const std::vector<int32_t> oldTip = internal::meshData(mesh).tip;
    const std::size_t oldV = mesh.vertexCount();
    mesh.extrude(tipFaces, options);  // transactional on its own
    const MeshData& d = internal::meshData(mesh);
    EditResult r;
    r.vertexMap.resize(oldV);
    for (std::size_t v = 0; v < oldV; ++v) r.vertexMap[v] = int32_t(v);
    for (std::size_t b = 0; b < oldTip.size(); ++b)
        for (int32_t k = 0; k <= oldTip[b]; ++k) r.faceMap.push_back(d.faceOffset[b] + k);
    // The new vertices and tip faces are those no old id maps to.
    fillOrigins(r, d.positions.size(), std::size_t(d.faceOffset.back()));
    r.topologyRevision = mesh.topologyRevision();  // drawn by extrude
    return r;
}

EditResult faceDelete(HairMesh& mesh, Span<const int32_t> tipFaces)
{
    static const char* op = "face delete";
    const MeshData& m = internal::meshData(mesh);
    const std::size_t B = m.arity.size();
    if (tipFaces.empty()) failArg(op, "no faces selected");
    std::vector<uint8_t> sel(B, 0);
    for (int32_t f : tipFaces) {
        FaceRef r = faceRef(m, f, op);
        if (r.layer != m.tip[r.bundle])
            failOp(op, "face ", f, " is not a tip face (bundle ", r.bundle, " continues to layer ",
                   m.tip[r.bundle], ")");
        if (sel[r.bundle]) failArg(op, "face ", f, " is selected twice");
        sel[r.bundle] = 1;
    }

    auto d = std::make_unique<MeshData>();
    d->positions = m.positions;
    d->parent = m.parent;
    d->layer = m.layer;
    std::vector<int32_t> bundleMap(B, -1);
    d->corners.reserve(m.corners.size());
    for (std::size_t b = 0; b < B; ++b) {
        if (sel[b] && m.tip[b] == 0) continue;  // the root face goes, and the bundle with it
        int32_t tip = m.tip[b] - sel[b];
        bundleMap[b] = int32_t(d->arity.size());
        d->arity.push_back(m.arity[b]);
        d->tip.push_back(tip);
        auto first = m.corners.begin() + m.cornerOffset[b];
        d->corners.insert(d->corners.end(), first, first + int64_t(m.arity[b]) * (tip + 1));
    }
    d->rebuildOffsets();
    EditResult r;
    d->compactVertices(&r.vertexMap);
    r.faceMap.reserve(std::size_t(m.faceOffset.back()));
    for (std::size_t b = 0; b < B; ++b) {
        int32_t nb = bundleMap[b];
        for (int32_t k = 0; k <= m.tip[b]; ++k)
            r.faceMap.push_back(nb < 0 || k > d->tip[nb] ? -1 : d->faceOffset[nb] + k);
    }
    return commit(mesh, std::move(d), std::move(r), false);
}

} // namespace hairmesh
