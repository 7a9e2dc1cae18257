// SPDX-License-Identifier: Apache-2.0
// External/internal classification (paper 3.3). The volume's outer surface is made of the root
// faces, the tip faces, and the side quads of prisms that no other bundle shares. A side quad
// of bundle b between layers k and k+1 is fixed by its upper edge (its vertices' parents give
// the lower one), so counting upper edges over all prisms finds the shared quads.
#include "core/mesh_data.hpp"
#include "util/edge_key.hpp"

#include <algorithm>

namespace hairmesh {

std::vector<VertexClass> HairMesh::classifyVertices() const
{
    const internal::MeshData& m = *mData;
    const std::size_t V = m.positions.size(), B = m.arity.size();
    std::vector<VertexClass> cls(V, VertexClass::Internal);

    std::vector<uint64_t> edges;
    edges.reserve(m.corners.size());
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            for (int32_t i = 0, a = m.arity[b]; i < a; ++i)
                edges.push_back(internal::edgeKey(f[i], f[(i + 1) % a]));
        }
    std::sort(edges.begin(), edges.end());
    auto shared = [&](uint64_t e) {
        auto lo = std::lower_bound(edges.begin(), edges.end(), e);
        return lo + 1 < edges.end() && *(lo + 1) == e;
    };

    for (std::size_t b = 0; b < B; ++b) {
        const int32_t a = m.arity[b];
        const int32_t* tipFace = m.face(int32_t(b), m.tip[b]);
        for (int32_t i = 0; i < a; ++i) cls[tipFace[i]] = VertexClass::External;
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* hi = m.face(int32_t(b), k);
            const int32_t* lo = m.face(int32_t(b), k - 1);
            for (int32_t i = 0; i < a; ++i) {
                int32_t j = (i + 1) % a;
                if (shared(internal::edgeKey(hi[i], hi[j]))) continue;
                cls[hi[i]] = cls[hi[j]] = VertexClass::External;
                cls[lo[i]] = cls[lo[j]] = VertexClass::External;
            }
        }
    }
    for (std::size_t v = 0; v < V; ++v)
        if (m.parent[v] < 0) cls[v] = VertexClass::Root;
    return cls;
}

std::vector<uint8_t> HairMesh::externalMask() const
{
    auto cls = classifyVertices();
    std::vector<uint8_t> mask(cls.size());
    for (std::size_t v = 0; v < cls.size(); ++v) mask[v] = cls[v] != VertexClass::Internal;
    return mask;
}

} // namespace hairmesh
