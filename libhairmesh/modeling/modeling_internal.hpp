// SPDX-License-Identifier: Apache-2.0
// Pieces the modeling tools share: CSR adjacency, a point grid for near-point queries, the
// transactional wrapper and the relax step.
#pragma once

#include <hairmesh/modeling.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace hairmesh {
namespace internal {

inline bool finite(const Vec3& p)
{
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

struct Adjacency {
    std::vector<int64_t> offsets; // n + 1
    std::vector<int32_t> neighbours;
};
// From (element, neighbour) pairs (sorted and deduplicated here).
Adjacency fromPairs(std::size_t n, std::vector<std::pair<int32_t, int32_t>>& pairs);
Adjacency vertexAdjacency(const HairMesh& m);
Adjacency faceAdjacency(const HairMesh& m);

// Points bucketed in cubes of side h, for "every point within h of x" queries.
class PointGrid {
public:
    PointGrid(Span<const Vec3> points, double h);
    // Calls f(index) for every point in the 27 cells around x (a superset of those within h).
    template <typename F> void near(const Vec3& x, F&& f) const
    {
        const int64_t c[3] = {cell(x.x), cell(x.y), cell(x.z)};
        for (int64_t dz = -1; dz <= 1; ++dz)
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dx = -1; dx <= 1; ++dx) {
                    auto it = mCells.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
                    if (it == mCells.end()) continue;
                    for (int32_t i : it->second)
                        f(i);
                }
    }

private:
    int64_t cell(double v) const
    {
        const double c = std::floor(v / mH);
        return int64_t(std::max(-1e15, std::min(1e15, c)));
    }
    static uint64_t key(int64_t x, int64_t y, int64_t z)
    {
        return (uint64_t(x) * 73856093u) ^ (uint64_t(y) * 19349663u) ^ (uint64_t(z) * 83492791u);
    }
    double mH;
    std::unordered_map<uint64_t, std::vector<int32_t>> mCells;
};

// The diagonal of the bounding box of the positions (0 for none).
double boundsDiagonal(Span<const Vec3> positions);

// Checks vertex ids against the mesh; what names the operation in the message.
void checkVertices(const HairMesh& m, Span<const int32_t> ids, const char* what);

// Places the internal vertices again with the extra pins held (skipped when nothing is free);
// an unfinished solve is an error.
SolveResult relaxAfterEdit(HairMesh& m, const SolveOptions& solve, const std::vector<int32_t>& pins,
                           const char* what);

} // namespace internal
} // namespace hairmesh
