// SPDX-License-Identifier: Apache-2.0
// Seeded random sequences of topology operations: 10,000 sequences of up to 30 operations by
// default (HAIRMESH_RANDOM_SEQUENCES=N for more, HAIRMESH_RANDOM_SEED=S to replay one seed
// verbosely). Arguments are drawn mostly valid, sometimes not. After every step: validate(),
// the revision, the index maps against the meshes before and after (roots, layers, positions,
// corners); after every refusal: the mesh exactly as before. At the end of each sequence a
// save/load round trip (encodeMesh/decodeMesh) and a descriptor round trip. A failure prints its
// seed and the shortest failing prefix, as lines of `hairmesh edit --ops` syntax.
#include "topology_fixtures.hpp"

#include <hairmesh/hairmesh.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace hairmesh;

namespace {

// splitmix64: a small deterministic generator (tests cannot use the library's private one).
struct Rng {
    uint64_t s;
    uint64_t next()
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    int32_t below(std::size_t n) { return n == 0 ? 0 : int32_t(next() % n); }
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    bool chance(double p) { return unit() < p; }
};

// How the corners of a surviving face relate to its old corners.
enum class CornerCheck { Same, Divide, None };

struct Step {
    std::string text;  // in ops-file syntax
    CornerCheck corners = CornerCheck::Same;
    bool movesVertices = false;  // weld averages positions
    bool shiftsLayers = false;   // layer insert/remove
    std::function<EditResult(HairMesh&)> apply;
};

using Generator = bool (*)(const HairMesh&, Rng&, Step&);

std::string num(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
template <typename T>
std::string join(const std::vector<T>& v, const char* sep = ",")
{
    std::ostringstream s;
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? sep : "") << v[i];
    return s.str();
}
std::string edgesText(const std::vector<Edge>& es)
{
    std::string s;
    for (const Edge& e : es) s += " " + std::to_string(e.a) + "-" + std::to_string(e.b);
    return s;
}

// Mostly a face that exists; sometimes one that does not.
int32_t anyFace(const HairMesh& m, Rng& rng)
{
    if (rng.chance(0.02)) return rng.chance(0.5) ? -1 : int32_t(m.faceCount());
    return rng.below(m.faceCount());
}
int32_t anyVertex(const HairMesh& m, Rng& rng)
{
    if (rng.chance(0.02)) return int32_t(m.vertexCount()) + rng.below(3);
    return rng.below(m.vertexCount());
}
Edge anyEdge(const HairMesh& m, Rng& rng)
{
    int32_t f = rng.below(m.faceCount());
    auto c = m.faceCorners(f);
    int32_t i = rng.below(c.size());
    Edge e{c[i], c[(i + 1) % c.size()]};
    if (rng.chance(0.5)) std::swap(e.a, e.b);
    if (rng.chance(0.03)) e.b = anyVertex(m, rng);  // usually not an edge
    return e;
}
// Faces on layer k using vertex v.
std::vector<int32_t> facesUsing(const HairMesh& m, int32_t v, int32_t k)
{
    std::vector<int32_t> out;
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        if (m.bundleTip(int32_t(b)) < k) continue;
        for (int32_t c : m.bundleFace(int32_t(b), k))
            if (c == v) out.push_back(m.faceId(int32_t(b), k));
    }
    return out;
}

// Faces using each vertex on its own layer.
std::vector<int32_t> userCounts(const HairMesh& m)
{
    std::vector<int32_t> n(m.vertexCount(), 0);
    for (std::size_t f = 0; f < m.faceCount(); ++f)
        for (int32_t c : m.faceCorners(int32_t(f))) ++n[c];
    return n;
}
// Edges of layer >= 1 and the faces using each (as an unordered vertex pair).
std::map<std::pair<int32_t, int32_t>, int> upperEdges(const HairMesh& m)
{
    std::map<std::pair<int32_t, int32_t>, int> e;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        if (m.face(int32_t(f)).layer == 0) continue;
        auto c = m.faceCorners(int32_t(f));
        for (std::size_t i = 0; i < c.size(); ++i) {
            int32_t x = c[i], y = c[(i + 1) % c.size()];
            ++e[{std::min(x, y), std::max(x, y)}];
        }
    }
    return e;
}

bool genExtrude(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0 || m.vertexCount() > 250) return false;
    std::vector<int32_t> faces;
    std::string what;
    if (rng.chance(0.2)) {
        what = "all";
        faces = m.tipFaces();
    } else {
        auto tips = m.tipFaces();
        for (int n = 1 + rng.below(3); n > 0; --n) {
            int32_t f = rng.chance(0.1) ? anyFace(m, rng) : tips[rng.below(tips.size())];
            if (std::find(faces.begin(), faces.end(), f) == faces.end() || rng.chance(0.05))
                faces.push_back(f);
        }
        what = join(faces);
    }
    ExtrudeOptions o;
    if (rng.chance(0.7)) {
        o.mode = ExtrudeOptions::Mode::Translate;
        o.translation = Vec3(rng.unit() - 0.5, rng.unit() - 0.5, 0.5 + rng.unit());
        s.text = "extrude " + what + " translate=" + num(o.translation.x) + "," +
                 num(o.translation.y) + "," + num(o.translation.z);
    } else {
        o.distance = 0.25 + rng.unit();
        s.text = "extrude " + what + " distance=" + num(o.distance);
    }
    s.apply = [faces, o](HairMesh& x) { return faceExtrude(x, {faces.data(), faces.size()}, o); };
    return true;
}

bool genDelete(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0) return false;
    auto tips = m.tipFaces();
    std::vector<int32_t> faces;
    for (int n = 1 + rng.below(2); n > 0; --n) {
        int32_t f = rng.chance(0.15) ? anyFace(m, rng) : tips[rng.below(tips.size())];
        if (std::find(faces.begin(), faces.end(), f) == faces.end() || rng.chance(0.05))
            faces.push_back(f);
    }
    s.text = "delete " + join(faces);
    s.apply = [faces](HairMesh& x) { return faceDelete(x, {faces.data(), faces.size()}); };
    return true;
}

bool genInsertLayer(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0 || m.vertexCount() > 250) return false;
    std::vector<int32_t> faces{anyFace(m, rng)};
    if (rng.chance(0.2)) faces.push_back(anyFace(m, rng));  // often another layer: refused
    LayerInsertOptions o;
    o.t = rng.chance(0.03) ? 1.5 : rng.unit();
    s.text = "insert-layer " + join(faces) + " t=" + num(o.t);
    s.shiftsLayers = true;
    s.apply = [faces, o](HairMesh& x) { return layerInsert(x, {faces.data(), faces.size()}, o); };
    return true;
}

bool genRemoveLayer(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0) return false;
    std::vector<int32_t> faces{anyFace(m, rng)};
    if (rng.chance(0.2)) faces.push_back(anyFace(m, rng));
    s.text = "remove-layer " + join(faces);
    s.shiftsLayers = true;
    s.apply = [faces](HairMesh& x) { return layerRemove(x, {faces.data(), faces.size()}); };
    return true;
}

bool genSeparateVertex(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.vertexCount() == 0 || m.vertexCount() > 300) return false;
    int32_t v = anyVertex(m, rng);
    if (rng.chance(0.8)) {  // mostly a vertex that can be separated
        auto users = userCounts(m);
        std::vector<int32_t> good;
        for (std::size_t u = 0; u < users.size(); ++u)
            if (users[u] >= 2 && m.vertexLayers()[u] >= 1) good.push_back(int32_t(u));
        if (!good.empty()) v = good[rng.below(good.size())];
    }
    std::vector<int32_t> faces;
    if (v < int32_t(m.vertexCount()) && rng.chance(0.4)) {
        auto users = facesUsing(m, v, m.vertexLayers()[v]);
        for (int32_t f : users)
            if (rng.chance(0.5)) faces.push_back(f);
        if (rng.chance(0.05)) faces.push_back(anyFace(m, rng));
    }
    s.text =
        "separate-vertex " + std::to_string(v) + (faces.empty() ? "" : " faces=" + join(faces));
    s.apply = [v, faces](HairMesh& x) {
        return vertexSeparate(x, v, {faces.data(), faces.size()});
    };
    return true;
}

bool genSeparateEdge(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0 || m.vertexCount() > 300) return false;
    std::vector<Edge> edges{anyEdge(m, rng)};
    if (rng.chance(0.8)) {  // mostly an edge shared by two faces above the root
        std::vector<Edge> good;
        for (const auto& [e, n] : upperEdges(m))
            if (n >= 2) good.push_back({e.first, e.second});
        if (!good.empty()) edges[0] = good[rng.below(good.size())];
    }
    // Extend to a path on the same layer now and then.
    for (int n = rng.below(4); n > 0; --n) {
        int32_t end = edges.back().b;
        if (end < 0 || end >= int32_t(m.vertexCount())) break;
        auto faces = facesUsing(m, end, m.vertexLayers()[end]);
        if (faces.empty()) break;
        auto c = m.faceCorners(faces[rng.below(faces.size())]);
        int32_t i = int32_t(std::find(c.begin(), c.end(), end) - c.begin());
        int32_t next = c[rng.chance(0.5) ? (i + 1) % c.size() : (i + c.size() - 1) % c.size()];
        edges.push_back({end, next});
    }
    s.text = "separate-edge" + edgesText(edges);
    s.apply = [edges](HairMesh& x) { return edgeSeparate(x, {edges.data(), edges.size()}); };
    return true;
}

// Another vertex of v's layer with the same root, if any.
int32_t sibling(const HairMesh& m, int32_t v, Rng& rng)
{
    std::vector<int32_t> out;
    const int32_t r = m.rootVertex(v), k = m.vertexLayers()[v];
    for (std::size_t u = 0; u < m.vertexCount(); ++u)
        if (int32_t(u) != v && m.vertexLayers()[u] == k && m.rootVertex(int32_t(u)) == r)
            out.push_back(int32_t(u));
    return out.empty() ? -1 : out[rng.below(out.size())];
}

WeldPosition weldPosition(Rng& rng, std::string& text)
{
    bool first = rng.chance(0.3);
    text += first ? " at=first" : "";
    return first ? WeldPosition::First : WeldPosition::Mean;
}

bool genWeldVertex(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.vertexCount() < 2) return false;
    std::vector<int32_t> vs{rng.below(m.vertexCount())};
    if (rng.chance(0.8)) {  // mostly a vertex that has a sibling (separated before)
        std::map<std::pair<int32_t, int32_t>, int> perRoot;  // (layer, root) -> vertices
        for (std::size_t u = 0; u < m.vertexCount(); ++u)
            ++perRoot[{m.vertexLayers()[u], m.rootVertex(int32_t(u))}];
        std::vector<int32_t> good;
        for (std::size_t u = 0; u < m.vertexCount(); ++u)
            if (perRoot[{m.vertexLayers()[u], m.rootVertex(int32_t(u))}] >= 2)
                good.push_back(int32_t(u));
        if (!good.empty()) vs[0] = good[rng.below(good.size())];
    }
    int32_t u = rng.chance(0.85) ? sibling(m, vs[0], rng) : -1;
    vs.push_back(u >= 0 ? u : anyVertex(m, rng));
    if (rng.chance(0.15)) {
        int32_t w = sibling(m, vs[0], rng);
        vs.push_back(w >= 0 ? w : anyVertex(m, rng));
    }
    s.text = "weld-vertex " + join(vs, " ");
    WeldPosition p = weldPosition(rng, s.text);
    s.movesVertices = true;
    s.apply = [vs, p](HairMesh& x) { return vertexWeld(x, {vs.data(), vs.size()}, p); };
    return true;
}

bool genWeldEdge(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0) return false;
    Edge e = anyEdge(m, rng);
    if (rng.chance(0.8)) {  // mostly an edge with a separated twin on its layer
        std::map<std::tuple<int32_t, int32_t, int32_t>, std::vector<Edge>>
            perRoot; // (layer, roots)
        for (const auto& [x, n] : upperEdges(m)) {
            int32_t ra = m.rootVertex(x.first), rb = m.rootVertex(x.second);
            perRoot[{m.vertexLayers()[x.first], std::min(ra, rb), std::max(ra, rb)}].push_back(
                {x.first, x.second});
        }
        std::vector<Edge> good;
        for (const auto& [k, list] : perRoot)
            if (list.size() >= 2) good.insert(good.end(), list.begin(), list.end());
        if (!good.empty()) e = good[rng.below(good.size())];
    }
    std::vector<Edge> edges{e};
    if (e.a >= 0 && e.b >= 0 && e.a < int32_t(m.vertexCount()) && e.b < int32_t(m.vertexCount()) &&
        rng.chance(0.9)) {
        // Another edge of the layer on the same root edge.
        const int32_t ra = m.rootVertex(e.a), rb = m.rootVertex(e.b), k = m.vertexLayers()[e.a];
        std::vector<Edge> match;
        for (std::size_t b = 0; b < m.bundleCount(); ++b) {
            if (m.bundleTip(int32_t(b)) < k) continue;
            auto c = m.bundleFace(int32_t(b), k);
            for (std::size_t i = 0; i < c.size(); ++i) {
                Edge x{c[i], c[(i + 1) % c.size()]};
                int32_t xa = m.rootVertex(x.a), xb = m.rootVertex(x.b);
                bool same = (x.a == e.a && x.b == e.b) || (x.a == e.b && x.b == e.a);
                if (!same && ((xa == ra && xb == rb) || (xa == rb && xb == ra))) match.push_back(x);
            }
        }
        edges.push_back(match.empty() ? anyEdge(m, rng) : match[rng.below(match.size())]);
    } else {
        edges.push_back(anyEdge(m, rng));
    }
    s.text = "weld-edge" + edgesText(edges);
    WeldPosition p = weldPosition(rng, s.text);
    s.movesVertices = true;
    s.apply = [edges, p](HairMesh& x) { return edgeWeld(x, {edges.data(), edges.size()}, p); };
    return true;
}

bool genDivideFace(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0 || m.bundleCount() > 40) return false;
    int32_t f = anyFace(m, rng);
    int32_t a = f >= 0 && f < int32_t(m.faceCount()) ? int32_t(m.faceCorners(f).size()) : 4;
    int32_t i = rng.below(a + (rng.chance(0.03) ? 1 : 0)), j = rng.below(a);
    s.text = "divide-face " + std::to_string(f) + " " + std::to_string(i) + " " + std::to_string(j);
    s.corners = CornerCheck::Divide;
    s.apply = [f, i, j](HairMesh& x) { return faceDivide(x, f, i, j); };
    return true;
}

bool genDivideEdge(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.faceCount() == 0 || m.vertexCount() > 250) return false;
    Edge e = anyEdge(m, rng);
    double t = rng.chance(0.03) ? 0.0 : 0.05 + 0.9 * rng.unit();
    s.text = "divide-edge " + std::to_string(e.a) + "-" + std::to_string(e.b) + " t=" + num(t);
    s.corners = CornerCheck::Divide;
    s.apply = [e, t](HairMesh& x) { return edgeDivide(x, e, t); };
    return true;
}

// Subdivision (libhairmesh/subdiv): one Catmull-Clark or Loop level of a few bundles or all.
// Faces are replaced, so the corner check is off; Loop on quads is a refusal path.
bool genSubdivide(const HairMesh& m, Rng& rng, Step& s)
{
    if (m.bundleCount() == 0 || m.bundleCount() > 40 || m.vertexCount() > 250) return false;
    const bool loop = rng.chance(0.4);
    const SubdivScheme scheme = loop ? SubdivScheme::Loop : SubdivScheme::CatmullClark;
    s.corners = CornerCheck::None;
    s.movesVertices = true;  // old vertices become Catmull-Clark/Loop vertex points
    s.text = std::string("subdivide ") + (loop ? "loop" : "catmull-clark");
    if (rng.chance(0.3)) {
        s.apply = [scheme](HairMesh& x) { return subdivideAll(x, scheme, 1); };
        return true;
    }
    std::vector<int32_t> bundles;
    const int n = 1 + rng.below(3);
    for (int i = 0; i < n; ++i) {
        int32_t b =
            rng.chance(0.03) ? int32_t(m.bundleCount()) : int32_t(rng.below(m.bundleCount()));
        if (std::find(bundles.begin(), bundles.end(), b) == bundles.end()) bundles.push_back(b);
    }
    s.text += " bundles=" + join(bundles);
    s.apply = [scheme, bundles](HairMesh& x) { return subdivide(x, scheme, bundles, 1); };
    return true;
}

struct OpKind {
    const char* name;
    int weight;
    Generator gen;
    bool canSucceed = true;
};
const std::vector<OpKind>& opKinds()
{
    static const std::vector<OpKind> k = {
        {"extrude", 4, genExtrude},           {"delete", 2, genDelete},
        {"insert-layer", 2, genInsertLayer},  {"remove-layer", 2, genRemoveLayer},
        {"separate-vertex", 3, genSeparateVertex}, {"separate-edge", 3, genSeparateEdge},
        {"weld-vertex", 3, genWeldVertex},    {"weld-edge", 2, genWeldEdge},
        {"divide-face", 1, genDivideFace},    {"divide-edge", 1, genDivideEdge},
        {"subdivide", 1, genSubdivide},
    };
    return k;
}

struct Stats {
    std::map<std::string, long> ok, refused;
};

// The start mesh of a sequence: a small grid with 0-2 layers, a triangle fan, or mixed polygons.
HairMesh startMesh(Rng& rng, std::string& text)
{
    int kind = rng.below(4);
    if (kind <= 1) {
        int nx = 1 + rng.below(3), ny = 1 + rng.below(3), layers = rng.below(3);
        text = "grid " + std::to_string(nx) + "x" + std::to_string(ny) + ", " +
               std::to_string(layers) + " layers";
        return fixtures::grid(nx, ny, layers);
    }
    if (kind == 2) {
        text = "hexagon fan of 6 triangles";
        std::vector<Vec3> p{{0, 0, 0}};
        for (int i = 0; i < 6; ++i)
            p.push_back(Vec3(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0));
        std::vector<int32_t> sizes(6, 3), idx;
        for (int i = 0; i < 6; ++i) idx.insert(idx.end(), {0, 1 + i, 1 + (i + 1) % 6});
        return HairMesh::fromPolygons(p, sizes, idx);
    }
    text = "mixed: quad, triangle, pentagon";
    std::vector<Vec3> p{{0, 0, 0},   {1, 0, 0},   {1, 1, 0},      {0, 1, 0},
                        {2, 0.5, 0}, {0.5, 2, 0}, {-0.5, 1.8, 0}, {-0.6, 1.2, 0}};
    std::vector<int32_t> sizes{4, 3, 5}, idx{0, 1, 2, 3, 1, 4, 2, 3, 2, 5, 6, 7};
    return HairMesh::fromPolygons(p, sizes, idx);
}

bool cyclicSubsequence(const std::vector<int32_t>& small, Span<const int32_t> big)
{
    const std::size_t n = big.size();
    for (std::size_t start = 0; start < n; ++start) {
        std::size_t j = 0;
        for (std::size_t i = 0; i < n && j < small.size(); ++i)
            if (big[(start + i) % n] == small[j]) ++j;
        if (j == small.size()) return true;
    }
    return false;
}

// Checks one successful step; returns a description of the first problem, or "".
std::string checkStep(const HairMesh& before, const HairMesh& after, const EditResult& r,
                      const Step& s)
{
    auto errors = after.validate();
    if (!errors.empty()) return "validate(): " + errors[0];
    if (after.topologyRevision() == before.topologyRevision()) return "the revision did not change";
    if (r.topologyRevision != after.topologyRevision())
        return "EditResult has another revision than the mesh";
    if (r.vertexMap.size() != before.vertexCount() || r.faceMap.size() != before.faceCount())
        return "maps have the wrong size";
    if (r.vertexOrigin.size() != after.vertexCount() || r.faceOrigin.size() != after.faceCount())
        return "origins have the wrong size";
    const int32_t V = int32_t(after.vertexCount()), F = int32_t(after.faceCount());
    for (std::size_t v = 0; v < r.vertexMap.size(); ++v) {
        int32_t n = r.vertexMap[v];
        if (n < -1 || n >= V) return "vertexMap[" + std::to_string(v) + "] is out of range";
        if (n < 0) continue;
        int32_t oldRoot = before.rootVertex(int32_t(v));
        if (r.vertexMap[oldRoot] != after.rootVertex(n))
            return "vertex " + std::to_string(v) + " -> " + std::to_string(n) +
                   " changed its root vertex";
        if (!s.shiftsLayers && before.vertexLayers()[v] != after.vertexLayers()[n])
            return "vertex " + std::to_string(v) + " changed layer";
        if (!s.movesVertices &&
            std::memcmp(&before.positions()[v], &after.positions()[n], sizeof(Vec3)) != 0)
            return "vertex " + std::to_string(v) + " moved";
    }
    for (int32_t o : r.vertexOrigin)
        if (o < -1 || o >= int32_t(before.vertexCount())) return "a vertex origin is out of range";
    for (int32_t o : r.faceOrigin)
        if (o < -1 || o >= int32_t(before.faceCount())) return "a face origin is out of range";
    std::vector<uint8_t> hit(std::size_t(F), 0);
    for (std::size_t f = 0; f < r.faceMap.size(); ++f) {
        int32_t n = r.faceMap[f];
        if (n < -1 || n >= F) return "faceMap[" + std::to_string(f) + "] is out of range";
        if (n < 0) continue;
        if (hit[n]++) return "two old faces map to face " + std::to_string(n);
        auto oc = before.faceCorners(int32_t(f));
        auto nc = after.faceCorners(n);
        if (s.corners == CornerCheck::Same) {
            if (oc.size() != nc.size()) return "face " + std::to_string(f) + " changed arity";
            for (std::size_t i = 0; i < oc.size(); ++i)
                if (r.vertexMap[oc[i]] != nc[i] && r.vertexOrigin[nc[i]] != oc[i])
                    return "corner " + std::to_string(i) + " of face " + std::to_string(f) +
                           " does not correspond";
        } else if (s.corners == CornerCheck::Divide) {
            std::vector<int32_t> mapped;
            for (int32_t c : oc) mapped.push_back(r.vertexMap[c]);
            std::vector<int32_t> now(nc.begin(), nc.end());
            bool ok = mapped.size() <= now.size()
                          ? cyclicSubsequence(mapped, nc)
                          : cyclicSubsequence(now, {mapped.data(), mapped.size()});
            if (!ok)
                return "face " + std::to_string(f) +
                       " is neither a part nor an extension of its old self";
        }
    }
    return "";
}

std::string roundTrip(const HairMesh& m)
{
    auto bytes = encodeMesh(m);
    HairMesh back = decodeMesh(bytes.data(), bytes.size(), "round trip");
    if (back != m) return "encodeMesh/decodeMesh round trip differs";
    if (HairMesh::fromDescriptor(m.descriptor()) != m) return "descriptor round trip differs";
    // The layered OBJ cage (io.hpp) reads back to an equal mesh with its metadata.
    HairMesh cage = parseLayeredObj(formatLayeredObj(m), "round trip.obj");
    if (cage != m || cage.units() != m.units() || cage.groupNames() != m.groupNames() ||
        !std::equal(cage.bundleGroups().begin(), cage.bundleGroups().end(),
                    m.bundleGroups().begin(), m.bundleGroups().end()))
        return "layered OBJ round trip differs";
    return "";
}

struct Outcome {
    int failedStep = -1;  // -1: passed; steps.size(): the final round trip
    std::string message;
    std::string start;
    std::vector<std::string> steps;
    std::vector<bool> applied;  // per step: succeeded (else refused)
    HairMesh final;
};

// Runs one seeded sequence of at most maxSteps steps. roundTripEachStep also checks the round
// trip after every step (used to find the shortest failing prefix).
Outcome runSequence(uint64_t seed, int maxSteps, bool roundTripEachStep, Stats* stats, bool verbose)
{
    Outcome out;
    Rng rng{seed * 0x2545f4914f6cdd1dull + 12345};
    HairMesh m = startMesh(rng, out.start);
    const int length = 1 + rng.below(30);
    const auto& kinds = opKinds();
    int total = 0;
    for (const auto& k : kinds) total += k.weight;
    for (int step = 0; step < length && step < maxSteps; ++step) {
        Step s;
        const OpKind* kind = nullptr;
        for (int tries = 0; tries < 20 && !kind; ++tries) {
            int w = rng.below(std::size_t(total));
            for (const auto& k : kinds) {
                if (w < k.weight) { kind = &k; break; }
                w -= k.weight;
            }
            s = Step{};
            if (!kind->gen(m, rng, s)) kind = nullptr;
        }
        if (!kind) break;  // nothing applies (an empty mesh can only be left alone)
        out.steps.push_back(s.text);
        if (verbose) std::printf("  %s\n", s.text.c_str());
        const HairMesh before = m;
        const uint64_t hash = m.hash(), revision = m.topologyRevision();
        std::string problem;
        try {
            EditResult r = s.apply(m);
            out.applied.push_back(true);
            problem = checkStep(before, m, r, s);
            if (stats) ++stats->ok[kind->name];
        } catch (const Error& e) {
            out.applied.push_back(false);
            if (!(m == before) || m.hash() != hash || m.topologyRevision() != revision)
                problem = std::string("refused (") + e.what() + ") but the mesh changed";
            if (stats) ++stats->refused[kind->name];
            if (verbose) std::printf("    refused: %s\n", e.what());
        } catch (const std::exception& e) {
            problem = std::string("threw a non-Error exception: ") + e.what();
        }
        if (problem.empty() && roundTripEachStep) problem = roundTrip(m);
        if (!problem.empty()) {
            out.failedStep = step;
            out.message = problem;
            return out;
        }
    }
    std::string problem = roundTrip(m);
    if (!problem.empty()) {
        out.failedStep = int(out.steps.size());
        out.message = problem;
    }
    out.final = m;
    return out;
}

std::string describeFailure(uint64_t seed)
{
    // The full run failed; rerun with every check after every step for the shortest prefix.
    Outcome o = runSequence(seed, 1 << 30, true, nullptr, false);
    if (o.failedStep < 0) o = runSequence(seed, 1 << 30, false, nullptr, false);
    std::ostringstream s;
    int n = std::min<int>(o.failedStep + 1, int(o.steps.size()));
    s << "seed " << seed << " (replay: HAIRMESH_RANDOM_SEED=" << seed
      << "), start mesh: " << o.start << "\nshortest failing prefix, " << n << " operations:\n";
    for (int i = 0; i < n; ++i) s << "  " << o.steps[i] << "\n";
    s << "failure: " << o.message;
    // The start mesh and the prefix as files, to replay with hairmesh edit MESH --ops OPS.
    Rng rng{seed * 0x2545f4914f6cdd1dull + 12345};
    std::string ignored;
    const std::string base =
        std::string(HAIRMESH_TEST_TMP) + "/topology_seed_" + std::to_string(seed);
    try {
        saveMesh(startMesh(rng, ignored), base + ".hmesh");
        std::ofstream ops(base + ".ops");
        for (int i = 0; i < n; ++i) ops << o.steps[i] << "\n";
        s << "\nreplay: hairmesh edit " << base << ".hmesh --ops " << base << ".ops -o out.hmesh";
    } catch (const std::exception&) {
    }
    return s.str();
}

long envNumber(const char* name, long def)
{
    const char* v = std::getenv(name);
    return v && *v ? std::strtol(v, nullptr, 10) : def;
}

} // namespace

TEST_CASE("random sequences of topology operations keep the mesh valid", "[topology][random]")
{
    const long replay = envNumber("HAIRMESH_RANDOM_SEED", -1);
    if (replay >= 0) {
        std::printf("seed %ld:\n", replay);
        Outcome o = runSequence(uint64_t(replay), 1 << 30, true, nullptr, true);
        if (o.failedStep >= 0) FAIL(describeFailure(uint64_t(replay)));
        return;
    }
    const long count = envNumber("HAIRMESH_RANDOM_SEQUENCES", 10000);
    Stats stats;
    long failures = 0;
    for (long seed = 0; seed < count; ++seed) {
        Outcome o = runSequence(uint64_t(seed), 1 << 30, false, &stats, false);
        if (o.failedStep >= 0) {
            ++failures;
            FAIL_CHECK(describeFailure(uint64_t(seed)));
            if (failures >= 5) break;
        }
    }
    CHECK(failures == 0);
    // Every operation must have been exercised both ways, or the sequences prove little.
    for (const auto& k : opKinds()) {
        INFO(k.name << ": " << stats.ok[k.name] << " applied, " << stats.refused[k.name]
                    << " refused");
        CHECK(stats.ok[k.name] >= count / 100);
        CHECK(stats.refused[k.name] >= 1);
    }
    std::string summary;
    for (const auto& k : opKinds())
        summary += std::string(k.name) + " " + std::to_string(stats.ok[k.name]) + "/" +
                   std::to_string(stats.refused[k.name]) + "  ";
    WARN("applied/refused: " << summary);
}

TEST_CASE("hairmesh edit replays the applied steps of random sequences to the same mesh",
          "[topology][random][cli]")
{
    for (uint64_t seed = 0; seed < 12; ++seed) {
        Outcome o = runSequence(seed, 1 << 30, false, nullptr, false);
        REQUIRE(o.failedStep < 0);
        Rng rng{seed * 0x2545f4914f6cdd1dull + 12345};
        std::string ignored;
        const std::string base =
            std::string(HAIRMESH_TEST_TMP) + "/topology_replay_" + std::to_string(seed);
        saveMesh(startMesh(rng, ignored), base + ".hmesh");
        int applied = 0;
        {
            std::ofstream ops(base + ".ops");
            for (std::size_t i = 0; i < o.steps.size(); ++i)
                if (o.applied[i]) { ops << o.steps[i] << "\n"; ++applied; }
        }
        if (applied == 0) continue;
        std::string cmd = std::string(HAIRMESH_CLI) + " edit " + base + ".hmesh --ops " + base +
                          ".ops -o " + base + ".out.hmesh > " + base + ".log 2>&1";
        INFO("seed " << seed << ": " << cmd);
        REQUIRE(std::system(cmd.c_str()) == 0);
        CHECK(loadMesh(base + ".out.hmesh") == o.final);
    }
}
