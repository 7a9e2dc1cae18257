// SPDX-License-Identifier: Apache-2.0
// Grows strands through the installed library; exits 0 only when they look right.
#include <hairmesh/hairmesh.hpp>

#include <cstdio>

int main()
{
    using namespace hairmesh;
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::vector<int32_t> sizes = {4}, idx = {0, 1, 2, 3};
    HairMesh m = HairMesh::fromPolygons({p.data(), p.size()}, {sizes.data(), 1}, {idx.data(), 4});
    m.extrudeAll();
    GrowOptions o;
    o.count = 10;
    Strands s = grow(m, o);
    std::printf("hairmesh %s: %zu strands, %zu points\n", HM_VERSION_STRING, s.strandCount(),
                s.pointCount());
    return s.strandCount() == 10 && s.pointCount() == 50 ? 0 : 1;
}
