// SPDX-License-Identifier: Apache-2.0
// validate(): every violation of the constraints of paper section 3.1, as readable messages.
#include "core/mesh_data.hpp"

#include <hairmesh/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hairmesh {
namespace internal {

bool rootFaceHasArea(const Vec3* c, std::size_t n)
{
    double perim = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 d = c[(i + 1) % n] - c[i];
        perim += std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    }
    double area = polygonArea(c, n);
    return !std::isfinite(area) || area > 1e-12 * perim * perim;
}

namespace {
struct Report {
    std::vector<std::string> out;
    std::size_t max;
    std::size_t dropped = 0;
    bool full() const { return out.size() >= max; }
    template <typename... A>
    void add(const A&... parts)
    {
        if (full()) { ++dropped; return; }
        std::ostringstream s;
        (s << ... << parts);
        out.push_back(s.str());
    }
};
} // namespace

namespace {

// The arrays have the lengths the counts imply (else nothing else can be checked).
bool checkArrays(Report& r, const MeshData& m)
{
    const std::size_t B = m.arity.size();
    if (m.parent.size() != m.positions.size() || m.layer.size() != m.positions.size()) {
        r.add("vertex arrays differ in length: ", m.positions.size(), " positions, ",
              m.parent.size(), " parents, ", m.layer.size(), " layers");
        return false;
    }
    if (m.tip.size() != B || m.cornerOffset.size() != B + 1 || m.faceOffset.size() != B + 1 ||
        int64_t(m.corners.size()) != m.cornerOffset[B]) {
        r.add("bundle arrays are inconsistent: ", B, " bundles, ", m.corners.size(), " corners");
        return false;
    }
    return true;
}

void checkPositions(Report& r, const MeshData& m)
{
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3& p = m.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            r.add("vertex ", v, " has a non-finite position (", p.x, ", ", p.y, ", ", p.z, ")");
        else if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate ||
                 std::abs(p.z) > kMaxCoordinate)
            r.add("vertex ", v, " has a coordinate beyond +-", kMaxCoordinate, " (", p.x, ", ",
                  p.y, ", ", p.z, "): strands are float and would overflow");
    }
}

// Parents: in range, acyclic, and layer(v) = layer(parent) + 1. False when the parent
// structure is broken (the neighbour rule below needs it).
bool checkParents(Report& r, const MeshData& m)
{
    const int64_t V = int64_t(m.positions.size());
    bool parentsOk = true;
    for (int64_t v = 0; v < V; ++v) {
        int32_t p = m.parent[v];
        if (p < -1 || p >= V) {
            r.add("vertex ", v, " has parent ", p, ", which does not exist");
            parentsOk = false;
        } else if (p == v) {
            r.add("vertex ", v, " is its own parent");
            parentsOk = false;
        }
    }
    if (!parentsOk) return false;
    // Depth-first with path compression; a path longer than V is a cycle.
    std::vector<int32_t> root(std::size_t(V), -1);
    for (int64_t v0 = 0; v0 < V; ++v0) {
        if (root[v0] >= 0) continue;
        std::vector<int32_t> path;
        int32_t v = int32_t(v0);
        while (root[v] < 0 && m.parent[v] >= 0) {
            path.push_back(v);
            if (int64_t(path.size()) > V) {
                r.add("the parent chain of vertex ", v0, " has a cycle");
                return false;
            }
            v = m.parent[v];
        }
        int32_t rv = root[v] >= 0 ? root[v] : v;
        root[v] = rv;
        for (int32_t q : path) root[q] = rv;
    }
    for (int64_t v = 0; v < V; ++v) {
        int32_t p = m.parent[v];
        int32_t expect = p < 0 ? 0 : m.layer[p] + 1;
        if (m.layer[v] != expect)
            r.add("vertex ", v, " is on layer ", m.layer[v], " but its parent ", p,
                  " implies layer ", expect);
    }
    return true;
}

// Each bundle's faces: corners in range, on their layer, not repeated; corner i on layer k a
// child of corner i on layer k - 1; a root face with area. Marks the vertices faces use.
void checkBundles(Report& r, const MeshData& m, std::vector<uint8_t>& used)
{
    const int64_t V = int64_t(m.positions.size());
    for (std::size_t b = 0; b < m.arity.size(); ++b) {
        const int32_t a = m.arity[b];
        const int32_t n = m.tip[b];
        if (a < 3) {
            r.add("bundle ", b, " has faces of ", a, " corners (at least 3 needed)");
            continue;
        }
        if (n < 0) { r.add("bundle ", b, " has tip layer ", n); continue; }
        bool rangeOk = true;
        for (int32_t k = 0; k <= n; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            for (int32_t i = 0; i < a; ++i) {
                int32_t v = f[i];
                if (v < 0 || v >= V) {
                    r.add("bundle ", b, ", layer ", k, ": corner ", i, " is vertex ", v,
                          ", which does not exist");
                    rangeOk = false;
                    continue;
                }
                used[v] = 1;
                if (m.layer[v] != k)
                    r.add("bundle ", b, ", layer ", k, ": corner ", i, " is vertex ", v,
                          ", which lies on layer ", m.layer[v],
                          " (faces must correspond layer by layer)");
                for (int32_t j = 0; j < i; ++j)
                    if (f[j] == v)
                        r.add("bundle ", b, ", layer ", k, ": vertex ", v, " is repeated (corners ",
                              j, " and ", i, ")");
            }
        }
        if (!rangeOk) continue;
        for (int32_t k = 1; k <= n; ++k) {
            const int32_t* lo = m.face(int32_t(b), k - 1);
            const int32_t* hi = m.face(int32_t(b), k);
            for (int32_t i = 0; i < a; ++i)
                if (m.parent[hi[i]] != lo[i])
                    r.add("bundle ", b, ": corner ", i, " on layer ", k, " is vertex ", hi[i],
                          ", whose parent is ", m.parent[hi[i]], ", but corner ", i, " on layer ",
                          k - 1, " is vertex ", lo[i],
                          " (the vertex map between layers must be one-to-many)");
        }
        // A root face needs area for roots to be sampled in it.
        const int32_t* f0 = m.face(int32_t(b), 0);
        Vec3 buf[64];
        std::vector<Vec3> heap;
        Vec3* c = buf;
        if (a > 64) { heap.resize(a); c = heap.data(); }
        for (int32_t i = 0; i < a; ++i) c[i] = m.positions[f0[i]];
        if (!rootFaceHasArea(c, std::size_t(a)))
            r.add("bundle ", b, ": its root face has zero area (degenerate)");
    }
}

// Faces that share a vertex above the root must be neighbours (share a vertex) at the root.
void checkNeighbours(Report& r, const MeshData& m)
{
    const int64_t V = int64_t(m.positions.size());
    std::vector<int32_t> firstUser(std::size_t(V), -1);
    for (std::size_t b = 0; b < m.arity.size(); ++b) {
        const int32_t a = m.arity[b];
        if (a < 3 || m.tip[b] < 0) continue;
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            for (int32_t i = 0; i < a; ++i) {
                int32_t v = f[i];
                if (v < 0 || v >= V) continue;
                int32_t other = firstUser[v];
                if (other < 0) { firstUser[v] = int32_t(b); continue; }
                if (other == int32_t(b)) continue;
                const int32_t* ra = m.face(int32_t(b), 0);
                const int32_t* rb = m.face(other, 0);
                bool share = false;
                for (int32_t x = 0; x < a && !share; ++x)
                    for (int32_t y = 0; y < m.arity[other] && !share; ++y) share = ra[x] == rb[y];
                if (!share)
                    r.add("bundles ", other, " and ", b, " share vertex ", v, " on layer ", k,
                          " but their root faces share no vertex");
            }
        }
    }
}

} // namespace

std::vector<std::string> validate(const MeshData& m, std::size_t maxMessages)
{
    Report r{{}, maxMessages};
    if (!checkArrays(r, m)) return r.out;
    const std::string groups = groupsError(m.groupNames, m.bundleGroup, m.arity.size());
    if (!groups.empty()) r.add("groups: ", groups);
    checkPositions(r, m);
    const bool parentsOk = checkParents(r, m);
    std::vector<uint8_t> used(m.positions.size(), 0);
    checkBundles(r, m, used);
    if (parentsOk) checkNeighbours(r, m);
    for (std::size_t v = 0; v < used.size(); ++v)
        if (!used[v]) r.add("vertex ", v, " is used by no face");
    if (r.dropped) r.out.push_back("... and " + std::to_string(r.dropped) + " more violations");
    return r.out;
}

} // namespace internal
} // namespace hairmesh
