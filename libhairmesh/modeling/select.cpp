// SPDX-License-Identifier: Apache-2.0
// Selections (select.hpp): criteria tested element by element, and grow/shrink as breadth-
// first rings over a CSR adjacency built from the public spans.
#include "modeling/modeling_internal.hpp"
#include "util/error.hpp"

#include <hairmesh/select.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {

namespace {

using internal::throwError;

void checkQuery(const SelectQuery& q, const char* what)
{
    if (q.sphere) {
        const auto& s = *q.sphere;
        if (!internal::finite(s.centre) || !std::isfinite(s.radius) || s.radius < 0)
            throwError(ErrorCode::InvalidArgument, what,
                       ": the sphere needs a finite centre and a radius >= 0");
    }
    if (q.box) {
        const auto& b = *q.box;
        if (!internal::finite(b.lo) || !internal::finite(b.hi))
            throwError(ErrorCode::InvalidArgument, what, ": the box corners are not finite");
        for (int a = 0; a < 3; ++a)
            if (b.lo[a] > b.hi[a])
                throwError(ErrorCode::InvalidArgument, what, ": the box is inverted on axis ",
                           "xyz"[a], " (", b.lo[a], " > ", b.hi[a], ")");
    }
    if (q.classes & ~uint32_t(SelectRoot | SelectExternal | SelectInternal | SelectTip))
        throwError(ErrorCode::InvalidArgument, what, ": unknown class flags ", q.classes);
}

// Per bundle: 1 when in one of the named groups (all 1 when no group is named).
std::vector<uint8_t> bundlesInGroups(const HairMesh& m, const std::vector<std::string>& groups)
{
    std::vector<uint8_t> in(m.bundleCount(), groups.empty() ? 1 : 0);
    for (const std::string& g : groups)
        for (int32_t b : m.groupBundles(g))
            in[std::size_t(b)] = 1;
    return in;
}

// Ids 0..count-1, or the query's ids checked against count.
std::vector<int32_t> candidates(const SelectQuery& q, std::size_t count, const char* what,
                                const char* element)
{
    std::vector<int32_t> ids;
    if (q.ids) {
        ids = *q.ids;
        for (int32_t i : ids)
            if (i < 0 || std::size_t(i) >= count)
                throwError(ErrorCode::InvalidArgument, what, ": ", element, " ", i,
                           " does not exist (the mesh has ", count, ")");
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    } else {
        ids.resize(count);
        for (std::size_t i = 0; i < count; ++i)
            ids[i] = int32_t(i);
    }
    return ids;
}

bool inRegion(const SelectQuery& q, const Vec3& p)
{
    if (q.sphere) {
        const Vec3 d = p - q.sphere->centre;
        if (glm::dot(d, d) > q.sphere->radius * q.sphere->radius) return false;
    }
    if (q.box)
        for (int a = 0; a < 3; ++a)
            if (p[a] < q.box->lo[a] || p[a] > q.box->hi[a]) return false;
    return true;
}

bool onLayer(const SelectQuery& q, int32_t layer)
{
    return !q.layers || std::find(q.layers->begin(), q.layers->end(), layer) != q.layers->end();
}

// Breadth-first rings over a CSR adjacency; steps < 0 erodes instead.
std::vector<int32_t> grow(const internal::Adjacency& adj, Span<const int32_t> ids, int steps,
                          const char* what, const char* element)
{
    const std::size_t n = adj.offsets.size() - 1;
    std::vector<uint8_t> in(n, 0);
    for (int32_t i : ids) {
        if (i < 0 || std::size_t(i) >= n)
            throwError(ErrorCode::InvalidArgument, what, ": ", element, " ", i,
                       " does not exist (the mesh has ", n, ")");
        in[std::size_t(i)] = 1;
    }
    // Stops early once a step changes nothing (a huge step count costs no more than needed).
    const int64_t count = steps < 0 ? -int64_t(steps) : int64_t(steps);
    for (int64_t s = 0; s < count; ++s) {
        std::vector<uint8_t> next = in;
        for (std::size_t v = 0; v < n; ++v) {
            if (!in[v]) continue;
            for (int64_t e = adj.offsets[v]; e < adj.offsets[v + 1]; ++e) {
                const int32_t u = adj.neighbours[std::size_t(e)];
                if (steps > 0)
                    next[std::size_t(u)] = 1;
                else if (!in[std::size_t(u)])
                    next[v] = 0;
            }
        }
        if (next == in) break;
        in.swap(next);
    }
    std::vector<int32_t> out;
    for (std::size_t v = 0; v < n; ++v)
        if (in[v]) out.push_back(int32_t(v));
    return out;
}

} // namespace

namespace internal {

Adjacency fromPairs(std::size_t n, std::vector<std::pair<int32_t, int32_t>>& pairs)
{
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    Adjacency a;
    a.offsets.assign(n + 1, 0);
    for (const auto& p : pairs)
        ++a.offsets[std::size_t(p.first) + 1];
    for (std::size_t i = 0; i < n; ++i)
        a.offsets[i + 1] += a.offsets[i];
    a.neighbours.reserve(pairs.size());
    for (const auto& p : pairs)
        a.neighbours.push_back(p.second);
    return a;
}

Adjacency vertexAdjacency(const HairMesh& m)
{
    std::vector<std::pair<int32_t, int32_t>> pairs;
    const auto corners = m.corners();
    const auto coff = m.cornerOffsets();
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        const int32_t a = m.bundleArity(int32_t(b));
        for (int64_t f = coff[b]; f < coff[b + 1]; f += a)
            for (int32_t i = 0; i < a; ++i) {
                const int32_t u = corners[std::size_t(f + i)];
                const int32_t w = corners[std::size_t(f + (i + 1) % a)];
                pairs.emplace_back(u, w);
                pairs.emplace_back(w, u);
            }
    }
    const auto parents = m.vertexParents();
    for (std::size_t v = 0; v < parents.size(); ++v)
        if (parents[v] >= 0) {
            pairs.emplace_back(int32_t(v), parents[v]);
            pairs.emplace_back(parents[v], int32_t(v));
        }
    return fromPairs(m.vertexCount(), pairs);
}

Adjacency faceAdjacency(const HairMesh& m)
{
    // Faces using each vertex (a vertex lies on one layer, so they share it).
    std::vector<std::pair<int32_t, int32_t>> uses, pairs;
    const auto offsets = m.faceOffsets();
    for (std::size_t b = 0; b < m.bundleCount(); ++b)
        for (int32_t k = 0; k <= m.bundleTip(int32_t(b)); ++k) {
            const int32_t f = offsets[b] + k;
            for (int32_t v : m.bundleFace(int32_t(b), k))
                uses.emplace_back(v, f);
            if (k > 0) {
                pairs.emplace_back(f, f - 1);
                pairs.emplace_back(f - 1, f);
            }
        }
    std::sort(uses.begin(), uses.end());
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        while (j < uses.size() && uses[j].first == uses[i].first)
            ++j;
        for (std::size_t a = i; a < j; ++a)
            for (std::size_t c = i; c < j; ++c)
                if (a != c) pairs.emplace_back(uses[a].second, uses[c].second);
        i = j;
    }
    return fromPairs(m.faceCount(), pairs);
}

} // namespace internal

std::vector<int32_t> selectVertices(const HairMesh& m, const SelectQuery& q)
{
    const char* what = "select vertices";
    checkQuery(q, what);
    std::vector<int32_t> ids = candidates(q, m.vertexCount(), what, "vertex");
    std::vector<uint8_t> grouped;
    if (!q.groups.empty()) {
        const auto inGroup = bundlesInGroups(m, q.groups);
        grouped.assign(m.vertexCount(), 0);
        for (std::size_t b = 0; b < m.bundleCount(); ++b)
            if (inGroup[b])
                for (int32_t k = 0; k <= m.bundleTip(int32_t(b)); ++k)
                    for (int32_t v : m.bundleFace(int32_t(b), k))
                        grouped[std::size_t(v)] = 1;
    }
    std::vector<VertexClass> cls;
    std::vector<uint8_t> tip;
    if (q.classes) {
        cls = m.classifyVertices();
        tip.assign(m.vertexCount(), 0);
        for (std::size_t b = 0; b < m.bundleCount(); ++b)
            if (m.bundleTip(int32_t(b)) > 0)
                for (int32_t v : m.bundleFace(int32_t(b), m.bundleTip(int32_t(b))))
                    tip[std::size_t(v)] = 1;
    }
    const auto layers = m.vertexLayers();
    const auto pos = m.positions();
    std::vector<int32_t> out;
    for (int32_t v : ids) {
        if (!onLayer(q, layers[std::size_t(v)])) continue;
        if (!grouped.empty() && !grouped[std::size_t(v)]) continue;
        if (!inRegion(q, pos[std::size_t(v)])) continue;
        if (q.classes) {
            const VertexClass c = cls[std::size_t(v)];
            const uint32_t flags = (c == VertexClass::Root ? SelectRoot : 0u) |
                                   (c == VertexClass::External ? SelectExternal : 0u) |
                                   (c == VertexClass::Internal ? SelectInternal : 0u) |
                                   (tip[std::size_t(v)] ? SelectTip : 0u);
            if (!(flags & q.classes)) continue;
        }
        out.push_back(v);
    }
    return out;
}

std::vector<int32_t> selectFaces(const HairMesh& m, const SelectQuery& q)
{
    const char* what = "select faces";
    checkQuery(q, what);
    if (q.classes & (SelectExternal | SelectInternal))
        throwError(ErrorCode::InvalidArgument, what,
                   ": faces are selected by class root or tip only (external and internal are "
                   "vertex classes)");
    std::vector<int32_t> ids = candidates(q, m.faceCount(), what, "face");
    const auto inGroup = bundlesInGroups(m, q.groups);
    const auto pos = m.positions();
    std::vector<int32_t> out;
    for (int32_t f : ids) {
        const FaceRef r = m.face(f);
        if (!onLayer(q, r.layer) || !inGroup[std::size_t(r.bundle)]) continue;
        if (q.sphere || q.box) {
            Vec3 c(0.0);
            const auto corners = m.faceCorners(f);
            for (int32_t v : corners)
                c += pos[std::size_t(v)];
            if (!inRegion(q, c / double(corners.size()))) continue;
        }
        if (q.classes) {
            const bool isTip = r.layer > 0 && r.layer == m.bundleTip(r.bundle);
            const uint32_t flags = (r.layer == 0 ? SelectRoot : 0u) | (isTip ? SelectTip : 0u);
            if (!(flags & q.classes)) continue;
        }
        out.push_back(f);
    }
    return out;
}

std::vector<int32_t> vertexNeighbours(const HairMesh& m, int32_t v)
{
    if (v < 0 || std::size_t(v) >= m.vertexCount())
        throwError(ErrorCode::InvalidArgument, "vertex neighbours: vertex ", v,
                   " does not exist (the mesh has ", m.vertexCount(), ")");
    const internal::Adjacency a = internal::vertexAdjacency(m);
    return {a.neighbours.begin() + a.offsets[std::size_t(v)],
            a.neighbours.begin() + a.offsets[std::size_t(v) + 1]};
}

std::vector<int32_t> faceNeighbours(const HairMesh& m, int32_t f)
{
    if (f < 0 || std::size_t(f) >= m.faceCount())
        throwError(ErrorCode::InvalidArgument, "face neighbours: face ", f,
                   " does not exist (the mesh has ", m.faceCount(), ")");
    const internal::Adjacency a = internal::faceAdjacency(m);
    return {a.neighbours.begin() + a.offsets[std::size_t(f)],
            a.neighbours.begin() + a.offsets[std::size_t(f) + 1]};
}

std::vector<int32_t> growVertexSelection(const HairMesh& m, Span<const int32_t> vertices, int steps)
{
    return grow(internal::vertexAdjacency(m), vertices, steps, "grow vertex selection", "vertex");
}

std::vector<int32_t> growFaceSelection(const HairMesh& m, Span<const int32_t> faces, int steps)
{
    return grow(internal::faceAdjacency(m), faces, steps, "grow face selection", "face");
}

std::vector<int32_t> faceVertices(const HairMesh& m, Span<const int32_t> faces)
{
    std::vector<int32_t> out;
    for (int32_t f : faces) {
        if (f < 0 || std::size_t(f) >= m.faceCount())
            throwError(ErrorCode::InvalidArgument, "face vertices: face ", f,
                       " does not exist (the mesh has ", m.faceCount(), ")");
        for (int32_t v : m.faceCorners(f))
            out.push_back(v);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

} // namespace hairmesh
