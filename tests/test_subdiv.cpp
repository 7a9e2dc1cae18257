// SPDX-License-Identifier: Apache-2.0
// Catmull-Clark and Loop subdivision of bundles (subdiv.hpp), checked against the subdivision
// rules computed here independently of OpenSubdiv.
#include <catch2/catch.hpp>

#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/subdiv.hpp>
#include <hairmesh/threads.hpp>
#include <hairmesh/topology.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <map>
#include <set>
#include <utility>
#include <vector>

using namespace hairmesh;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Deterministic jitter so that no rule holds by symmetry.
Vec3 jitter(int i, double amount)
{
    auto h = [](uint32_t x) {
        x ^= x >> 16;
        x *= 0x7feb352dU;
        x ^= x >> 15;
        x *= 0x846ca68bU;
        x ^= x >> 16;
        return double(x) / 4294967296.0 - 0.5;
    };
    return amount * Vec3(h(uint32_t(3 * i + 1)), h(uint32_t(3 * i + 2)), h(uint32_t(3 * i + 3)));
}

double dist(const Vec3& a, const Vec3& b)
{
    Vec3 d = a - b;
    return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

// The polygon mesh of one layer: faces of bundles reaching it, in bundle order.
struct LayerMesh {
    std::vector<int32_t> bundles;
    std::vector<std::vector<int32_t>> faces;
};

LayerMesh layerMesh(const HairMesh& m, int32_t k)
{
    LayerMesh l;
    for (int32_t b = 0; b < int32_t(m.bundleCount()); ++b) {
        if (m.bundleTip(b) < k) continue;
        auto f = m.bundleFace(b, k);
        l.bundles.push_back(b);
        l.faces.emplace_back(f.begin(), f.end());
    }
    return l;
}

using EdgeKey = std::pair<int32_t, int32_t>;
EdgeKey edge(int32_t a, int32_t b)
{
    return a < b ? EdgeKey(a, b) : EdgeKey(b, a);
}

// Catmull-Clark's rules (face, edge and vertex points), with the boundary rule "edges and
// corners": boundary edges give midpoints, boundary vertices (1/8, 3/4, 1/8) along the boundary,
// boundary vertices of one face stay.
struct CatmullClarkRef {
    std::vector<Vec3> facePoints;
    std::map<EdgeKey, Vec3> edgePoints;
    std::map<int32_t, Vec3> vertexPoints;
};

CatmullClarkRef catmullClark(const std::vector<Vec3>& P, const LayerMesh& l)
{
    CatmullClarkRef r;
    std::map<EdgeKey, std::vector<int32_t>> edgeFaces;
    std::map<int32_t, std::vector<int32_t>> vertexFaces;
    std::map<int32_t, std::set<int32_t>> vertexNeighbours;
    for (std::size_t f = 0; f < l.faces.size(); ++f) {
        const auto& c = l.faces[f];
        Vec3 s(0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            s += P[c[i]];
            int32_t a = c[i], b = c[(i + 1) % c.size()];
            edgeFaces[edge(a, b)].push_back(int32_t(f));
            vertexFaces[a].push_back(int32_t(f));
            vertexNeighbours[a].insert(b);
            vertexNeighbours[b].insert(a);
        }
        r.facePoints.push_back(s / double(c.size()));
    }
    for (auto& [e, fs] : edgeFaces) {
        Vec3 mid = 0.5 * (P[e.first] + P[e.second]);
        if (fs.size() == 2)
            r.edgePoints[e] =
                0.25 * (P[e.first] + P[e.second] + r.facePoints[fs[0]] + r.facePoints[fs[1]]);
        else
            r.edgePoints[e] = mid;
    }
    for (auto& [v, fs] : vertexFaces) {
        std::vector<int32_t> boundaryNeighbours;
        for (int32_t w : vertexNeighbours[v])
            if (edgeFaces[edge(v, w)].size() == 1) boundaryNeighbours.push_back(w);
        if (boundaryNeighbours.empty()) {
            const double n = double(vertexNeighbours[v].size());
            Vec3 Fa(0.0), Ra(0.0);
            for (int32_t f : fs)
                Fa += r.facePoints[f];
            Fa /= double(fs.size());
            for (int32_t w : vertexNeighbours[v])
                Ra += 0.5 * (P[v] + P[w]);
            Ra /= n;
            r.vertexPoints[v] = (Fa + 2.0 * Ra + (n - 3.0) * P[v]) / n;
        } else if (fs.size() == 1) {
            r.vertexPoints[v] = P[v]; // a corner
        } else {
            REQUIRE(boundaryNeighbours.size() == 2);
            r.vertexPoints[v] =
                0.75 * P[v] + 0.125 * (P[boundaryNeighbours[0]] + P[boundaryNeighbours[1]]);
        }
    }
    return r;
}

// Loop's rules on a closed triangle mesh: edge points 3/8, 3/8, 1/8, 1/8; vertex points with
// Loop's beta = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n.
struct LoopRef {
    std::map<EdgeKey, Vec3> edgePoints;
    std::map<int32_t, Vec3> vertexPoints;
};

LoopRef loopRules(const std::vector<Vec3>& P, const LayerMesh& l)
{
    LoopRef r;
    std::map<EdgeKey, std::vector<int32_t>> opposite;
    std::map<int32_t, std::set<int32_t>> nb;
    for (const auto& c : l.faces) {
        REQUIRE(c.size() == 3);
        for (int i = 0; i < 3; ++i) {
            opposite[edge(c[i], c[(i + 1) % 3])].push_back(c[(i + 2) % 3]);
            nb[c[i]].insert(c[(i + 1) % 3]);
            nb[c[i]].insert(c[(i + 2) % 3]);
        }
    }
    for (auto& [e, o] : opposite) {
        REQUIRE(o.size() == 2); // closed
        r.edgePoints[e] = 0.375 * (P[e.first] + P[e.second]) + 0.125 * (P[o[0]] + P[o[1]]);
    }
    for (auto& [v, ns] : nb) {
        const double n = double(ns.size());
        const double t = 0.375 + 0.25 * std::cos(2.0 * kPi / n);
        const double beta = (0.625 - t * t) / n;
        Vec3 s(0.0);
        for (int32_t w : ns)
            s += P[w];
        r.vertexPoints[v] = (1.0 - n * beta) * P[v] + beta * s;
    }
    return r;
}

HairMesh cubeMesh()
{
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i)
        p.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1) + jitter(i, 0.2));
    // Outward-facing quads.
    std::vector<int32_t> idx = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4,
                                2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    std::vector<int32_t> sizes(6, 4);
    return HairMesh::fromPolygons(p, sizes, idx);
}

HairMesh octahedronMesh()
{
    std::vector<Vec3> p = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 6; ++i)
        p[i] += jitter(i + 50, 0.2);
    std::vector<int32_t> idx = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    std::vector<int32_t> sizes(8, 3);
    return HairMesh::fromPolygons(p, sizes, idx);
}

// A grid of nx * ny quads in the xy plane.
HairMesh gridMesh(int nx, int ny)
{
    return fixtures::gridMesh(nx, ny, [](int i, int j) {
        return Vec3(i, j, 0.0) + Vec3(jitter(j * 100 + i, 0.2).x, jitter(j * 100 + i, 0.2).y, 0.0);
    });
}

// Extrude every tip face `layers` times, then move each layer's vertices apart (scaled and
// jittered) so that every layer has its own geometry.
void addLayers(HairMesh& m, int layers)
{
    for (int k = 0; k < layers; ++k) {
        ExtrudeOptions o;
        o.mode = ExtrudeOptions::Mode::Translate;
        o.translation = Vec3(0.1 * k, 0.0, 1.0);
        m.extrudeAll(o);
    }
    auto pos = m.positions();
    auto lay = m.vertexLayers();
    for (std::size_t v = 0; v < pos.size(); ++v)
        pos[v] = pos[v] * (1.0 + 0.15 * lay[v]) + jitter(int(v) + 1000, 0.05 * lay[v]);
}

void requireValid(const HairMesh& m)
{
    auto problems = m.validate();
    INFO((problems.empty() ? std::string() : problems.front()));
    REQUIRE(problems.empty());
}

constexpr double kTol = 1e-12;

} // namespace

TEST_CASE("Catmull-Clark on a closed cube matches the face, edge and vertex rules on every layer")
{
    HairMesh m = cubeMesh();
    addLayers(m, 3);
    const HairMesh before = m;
    REQUIRE(before.layerCount() == 4);
    SubdivBundleMap bmap;
    EditResult r = subdivideAll(m, SubdivScheme::CatmullClark, 1, &bmap);
    requireValid(m);
    REQUIRE(m.bundleCount() == 24);
    REQUIRE(bmap.offsets.size() == 7);
    REQUIRE(r.topologyRevision == m.topologyRevision());
    REQUIRE(r.topologyRevision != before.topologyRevision());
    // 8 + 12 + 6 vertices per layer.
    REQUIRE(m.vertexCount() == 4 * 26);
    REQUIRE(r.newVertices.size() == 4 * 18);
    REQUIRE(r.newFaces.size() == 24 * 4 - 6 * 4); // the first child of each face is mapped to
    REQUIRE(r.vertexOrigin.size() == m.vertexCount());
    REQUIRE(r.faceOrigin.size() == m.faceCount());
    for (int32_t v = 0; v < 32; ++v)
        REQUIRE(r.vertexOrigin[v] == v);
    for (int32_t v = 32; v < int32_t(m.vertexCount()); ++v)
        REQUIRE(r.vertexOrigin[v] == -1);

    std::vector<Vec3> P(before.positions().begin(), before.positions().end());
    for (int32_t k = 0; k < 4; ++k) {
        LayerMesh l = layerMesh(before, k);
        REQUIRE(l.faces.size() == 6);
        CatmullClarkRef ref = catmullClark(P, l);
        REQUIRE(ref.vertexPoints.size() == 8);
        for (std::size_t fi = 0; fi < l.faces.size(); ++fi) {
            const int32_t b = l.bundles[fi];
            const auto& c = l.faces[fi];
            const int32_t a = int32_t(c.size());
            REQUIRE(bmap.offsets[b + 1] - bmap.offsets[b] == a);
            REQUIRE(r.faceMap[before.faceId(b, k)] == m.faceId(bmap.offsets[b], k));
            for (int32_t i = 0; i < a; ++i)
                REQUIRE(r.faceOrigin[m.faceId(bmap.offsets[b] + i, k)] == before.faceId(b, k));
            for (int32_t i = 0; i < a; ++i) {
                const int32_t child = bmap.offsets[b] + i;
                REQUIRE(m.bundleArity(child) == 4);
                REQUIRE(m.bundleTip(child) == 3);
                auto cf = m.bundleFace(child, k);
                const auto pos = m.positions();
                // Child i: old corner i (same id), edge point (i, i+1), face point, edge (i-1, i).
                REQUIRE(cf[0] == c[i]);
                CHECK(dist(pos[cf[0]], ref.vertexPoints[c[i]]) < kTol);
                CHECK(dist(pos[cf[1]], ref.edgePoints[edge(c[i], c[(i + 1) % a])]) < kTol);
                CHECK(dist(pos[cf[2]], ref.facePoints[fi]) < kTol);
                CHECK(dist(pos[cf[3]], ref.edgePoints[edge(c[(i + a - 1) % a], c[i])]) < kTol);
                for (int j = 0; j < 4; ++j)
                    CHECK(m.vertexLayers()[cf[j]] == k);
            }
        }
    }
}

TEST_CASE("Catmull-Clark on an open grid follows the edge-and-corner boundary rule")
{
    HairMesh m = gridMesh(3, 2);
    addLayers(m, 1);
    const HairMesh before = m;
    SubdivBundleMap bmap;
    subdivideAll(m, SubdivScheme::CatmullClark, 1, &bmap);
    requireValid(m);
    std::vector<Vec3> P(before.positions().begin(), before.positions().end());
    for (int32_t k = 0; k < 2; ++k) {
        LayerMesh l = layerMesh(before, k);
        CatmullClarkRef ref = catmullClark(P, l);
        for (std::size_t fi = 0; fi < l.faces.size(); ++fi) {
            const auto& c = l.faces[fi];
            for (int32_t i = 0; i < 4; ++i) {
                auto cf = m.bundleFace(bmap.offsets[l.bundles[fi]] + i, k);
                const auto pos = m.positions();
                CHECK(dist(pos[cf[0]], ref.vertexPoints[c[i]]) < kTol);
                CHECK(dist(pos[cf[1]], ref.edgePoints[edge(c[i], c[(i + 1) % 4])]) < kTol);
                CHECK(dist(pos[cf[2]], ref.facePoints[fi]) < kTol);
            }
        }
    }
}

TEST_CASE("Loop on a closed octahedron matches Loop's edge and vertex rules on every layer")
{
    HairMesh m = octahedronMesh();
    addLayers(m, 2);
    const HairMesh before = m;
    SubdivBundleMap bmap;
    EditResult r = subdivideAll(m, SubdivScheme::Loop, 1, &bmap);
    requireValid(m);
    REQUIRE(m.bundleCount() == 32);
    REQUIRE(m.vertexCount() == 3 * (6 + 12));
    REQUIRE(r.newVertices.size() == 3 * 12);
    std::vector<Vec3> P(before.positions().begin(), before.positions().end());
    for (int32_t k = 0; k < 3; ++k) {
        LayerMesh l = layerMesh(before, k);
        LoopRef ref = loopRules(P, l);
        for (std::size_t fi = 0; fi < l.faces.size(); ++fi) {
            const int32_t b = l.bundles[fi];
            const auto& c = l.faces[fi];
            REQUIRE(bmap.offsets[b + 1] - bmap.offsets[b] == 4);
            const auto pos = m.positions();
            const Vec3 e01 = ref.edgePoints[edge(c[0], c[1])];
            const Vec3 e12 = ref.edgePoints[edge(c[1], c[2])];
            const Vec3 e20 = ref.edgePoints[edge(c[2], c[0])];
            const Vec3 expect[4][3] = {{ref.vertexPoints[c[0]], e01, e20},
                                       {ref.vertexPoints[c[1]], e12, e01},
                                       {ref.vertexPoints[c[2]], e20, e12},
                                       {e01, e12, e20}};
            for (int32_t i = 0; i < 4; ++i) {
                const int32_t child = bmap.offsets[b] + i;
                REQUIRE(m.bundleArity(child) == 3);
                auto cf = m.bundleFace(child, k);
                for (int j = 0; j < 3; ++j)
                    CHECK(dist(pos[cf[j]], expect[i][j]) < kTol);
            }
        }
    }
}

TEST_CASE("two levels in one call equal two single levels")
{
    for (SubdivScheme s : {SubdivScheme::CatmullClark, SubdivScheme::Loop}) {
        HairMesh a = s == SubdivScheme::Loop ? octahedronMesh() : cubeMesh();
        addLayers(a, 2);
        HairMesh b = a;
        SubdivBundleMap map2, mapA, mapB;
        EditResult r2 = subdivideAll(a, s, 2, &map2);
        EditResult r1 = subdivideAll(b, s, 1, &mapA);
        EditResult r1b = subdivideAll(b, s, 1, &mapB);
        requireValid(a);
        REQUIRE(a == b);
        for (std::size_t f = 0; f < r1.faceMap.size(); ++f)
            REQUIRE(r2.faceMap[f] == r1b.faceMap[r1.faceMap[f]]);
        for (std::size_t i = 0; i < mapA.offsets.size(); ++i)
            REQUIRE(map2.offsets[i] == mapB.offsets[mapA.offsets[i]]);
    }
}

TEST_CASE(
    "partial Catmull-Clark: the selection matches full subdivision, the ring gains edge points, "
    "the rest is unchanged")
{
    HairMesh m = gridMesh(5, 5);
    addLayers(m, 2);
    const HairMesh before = m;
    HairMesh full = m;
    SubdivBundleMap fullMap, bmap;
    subdivideAll(full, SubdivScheme::CatmullClark, 1, &fullMap);

    const int32_t selected = 2 * 5 + 2; // the middle quad
    std::vector<int32_t> sel = {selected};
    EditResult r = subdivide(m, SubdivScheme::CatmullClark, sel, 1, &bmap);
    requireValid(m);
    REQUIRE(m.bundleCount() == 25 - 1 + 4);
    REQUIRE(r.newFaces.size() == 3 * 3);
    // New vertices per layer: 1 face point + 4 edge points.
    REQUIRE(r.newVertices.size() == 3 * 5);

    const auto pos = m.positions();
    const auto fullPos = full.positions();
    // The children are exactly those of the full subdivision (same rules, same one-ring).
    for (int32_t c = 0; c < 4; ++c)
        for (int32_t k = 0; k <= 2; ++k) {
            auto pf = m.bundleFace(bmap.offsets[selected] + c, k);
            auto ff = full.bundleFace(fullMap.offsets[selected] + c, k);
            for (int j = 0; j < 4; ++j)
                CHECK(dist(pos[pf[j]], fullPos[ff[j]]) < kTol);
        }
    for (int32_t b = 0; b < 25; ++b) {
        if (b == selected) continue;
        const int32_t nb = bmap.offsets[b];
        REQUIRE(bmap.offsets[b + 1] == nb + 1);
        const int bi = b % 5, bj = b / 5;
        const int di = std::abs(bi - 2), dj = std::abs(bj - 2);
        const bool edgeNeighbour = di + dj == 1;
        const bool ring = di <= 1 && dj <= 1;
        REQUIRE(m.bundleArity(nb) == (edgeNeighbour ? 5 : 4));
        for (int32_t k = 0; k <= 2; ++k) {
            auto o = before.bundleFace(b, k);
            auto n = m.bundleFace(nb, k);
            if (!ring) {
                // Untouched: same corners (vertex ids survive) and bitwise the same positions.
                REQUIRE(std::vector<int32_t>(o.begin(), o.end()) ==
                        std::vector<int32_t>(n.begin(), n.end()));
                for (int j = 0; j < 4; ++j)
                    REQUIRE(pos[n[j]] == before.positions()[o[j]]);
            } else if (edgeNeighbour) {
                // The old corners in order with one edge point inserted, equal to the full
                // subdivision's edge point of that edge.
                int inserted = 0;
                for (int j = 0, oj = 0; j < 5; ++j) {
                    if (oj < 4 && n[j] == o[oj]) {
                        ++oj;
                        continue;
                    }
                    ++inserted;
                    REQUIRE(n[j] >= int32_t(before.vertexCount()));
                    CHECK(m.vertexLayers()[n[j]] == k);
                    // It is the selection's edge point: a corner of one of its children.
                    bool shared = false;
                    for (int32_t c = 0; c < 4; ++c)
                        for (int32_t x : m.bundleFace(bmap.offsets[selected] + c, k))
                            shared = shared || x == n[j];
                    CHECK(shared);
                }
                REQUIRE(inserted == 1);
            }
        }
    }
}

TEST_CASE("partial subdivision of a short bundle puts midpoints on its neighbours' higher layers")
{
    // Two quads side by side; only the left one is extruded twice more.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    std::vector<int32_t> idx = {0, 1, 4, 3, 1, 2, 5, 4}, sizes = {4, 4};
    HairMesh m = HairMesh::fromPolygons(p, sizes, idx);
    ExtrudeOptions o;
    o.mode = ExtrudeOptions::Mode::Translate;
    o.translation = Vec3(0, 0, 1);
    m.extrudeAll(o);
    std::vector<int32_t> tip0 = {m.faceId(0, 1)};
    m.extrude(tip0, o);
    std::vector<int32_t> tip1 = {m.faceId(0, 2)};
    m.extrude(tip1, o);
    m.positions()[m.bundleFace(0, 3)[2]] += Vec3(0.3, 0.1, 0.2); // bend the tall bundle
    const HairMesh before = m;
    std::vector<int32_t> sel = {1}; // the short bundle (tip 1)
    SubdivBundleMap bmap;
    subdivide(m, SubdivScheme::CatmullClark, sel, 1, &bmap);
    requireValid(m);
    const int32_t tall = bmap.offsets[0];
    REQUIRE(m.bundleArity(tall) == 5);
    REQUIRE(m.bundleTip(tall) == 3);
    const auto pos = m.positions();
    for (int32_t k = 2; k <= 3; ++k) {
        // Old face (0,1,4,3) shares edge 1-4 (corners 1 and 2) with the selection.
        auto f = m.bundleFace(tall, k);
        auto of = before.bundleFace(0, k);
        REQUIRE(f[1] == of[1]);
        REQUIRE(f[3] == of[2]);
        CHECK(dist(pos[f[2]], 0.5 * (before.positions()[of[1]] + before.positions()[of[2]])) <
              kTol);
        for (int j = 0; j < 4; ++j)
            REQUIRE(pos[of[j]] == before.positions()[of[j]]);
    }
}

TEST_CASE("Catmull-Clark where two bundles separate above layer 1 keeps a one-to-many vertex map")
{
    // Two quads sharing an edge on layers 0 and 1; on layer 2 each has its own copies of it.
    MeshDescriptor d;
    const Vec3 base[6] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    for (int i = 0; i < 6; ++i) {
        d.positions.push_back(base[i] + jitter(i + 300, 0.2));
        d.parents.push_back(-1);
    }
    for (int i = 0; i < 6; ++i) {
        d.positions.push_back(base[i] + Vec3(0, 0, 1) + jitter(i + 310, 0.2));
        d.parents.push_back(i);
    }
    const int32_t a2[4] = {6, 7, 10, 9}, b2[4] = {7, 8, 11, 10};
    for (int i = 0; i < 4; ++i) {
        d.positions.push_back(d.positions[a2[i]] + Vec3(-0.1, 0, 1) + jitter(i + 320, 0.2));
        d.parents.push_back(a2[i]);
    }
    for (int i = 0; i < 4; ++i) {
        d.positions.push_back(d.positions[b2[i]] + Vec3(0.1, 0, 1) + jitter(i + 330, 0.2));
        d.parents.push_back(b2[i]);
    }
    d.bundleArity = {4, 4};
    d.bundleTip = {2, 2};
    d.corners = {0, 1, 4, 3, 6, 7, 10, 9, 12, 13, 14, 15, 1, 2, 5, 4, 7, 8, 11, 10, 16, 17, 18, 19};
    HairMesh m = HairMesh::fromDescriptor(d);
    requireValid(m);
    const HairMesh before = m;
    SubdivBundleMap bmap;
    subdivideAll(m, SubdivScheme::CatmullClark, 1, &bmap);
    requireValid(m); // includes corner i on layer k+1 being a child of corner i on layer k
    std::vector<Vec3> P(before.positions().begin(), before.positions().end());
    const auto pos = m.positions();
    std::set<int32_t> sharedEdgePointChildren;
    for (int32_t k = 0; k < 3; ++k) {
        LayerMesh l = layerMesh(before, k);
        CatmullClarkRef ref = catmullClark(P, l);
        for (std::size_t fi = 0; fi < 2; ++fi) {
            const auto& c = l.faces[fi];
            for (int32_t i = 0; i < 4; ++i) {
                auto cf = m.bundleFace(bmap.offsets[l.bundles[fi]] + i, k);
                CHECK(dist(pos[cf[0]], ref.vertexPoints[c[i]]) < kTol);
                CHECK(dist(pos[cf[1]], ref.edgePoints[edge(c[i], c[(i + 1) % 4])]) < kTol);
                CHECK(dist(pos[cf[2]], ref.facePoints[fi]) < kTol);
                CHECK(dist(pos[cf[3]], ref.edgePoints[edge(c[(i + 3) % 4], c[i])]) < kTol);
            }
        }
    }
    // The point of the shared edge on layer 1 has two children on layer 2, one per side.
    auto a1 = m.bundleFace(bmap.offsets[0] + 1, 1); // child 1 of A: corner 1 then edge (1, 2)
    auto a2c = m.bundleFace(bmap.offsets[0] + 1, 2);
    auto b2c = m.bundleFace(bmap.offsets[1] + 0, 2); // child 0 of B: edge (3, 0) last
    auto b1c = m.bundleFace(bmap.offsets[1] + 0, 1);
    REQUIRE(a1[1] == b1c[3]); // one vertex on layer 1
    CHECK(a2c[1] != b2c[3]);  // two on layer 2
    CHECK(m.vertexParents()[a2c[1]] == a1[1]);
    CHECK(m.vertexParents()[b2c[3]] == a1[1]);
}

TEST_CASE("non-manifold and inconsistently oriented layers still give a valid mesh")
{
    // Three quads on one edge (0-1), one of them wound the other way, plus a quad touching the
    // fan only at vertex 2.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0},
                           {1, 0, 1}, {0, 0, 1}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}};
    for (std::size_t i = 0; i < p.size(); ++i)
        p[i] += jitter(int(i) + 700, 0.1);
    std::vector<int32_t> idx = {0, 1, 2, 3, 1, 0, 5, 4, 0, 1, 6, 7, 2, 8, 9, 10},
                         sizes = {4, 4, 4, 4};
    HairMesh m = HairMesh::fromPolygons(p, sizes, idx);
    addLayers(m, 2);
    HairMesh partial = m;
    SubdivBundleMap bmap;
    subdivideAll(m, SubdivScheme::CatmullClark, 1, &bmap);
    requireValid(m);
    REQUIRE(m.bundleCount() == 16);
    std::vector<int32_t> sel = {0};
    subdivide(partial, SubdivScheme::CatmullClark, sel, 1);
    requireValid(partial);
    REQUIRE(partial.bundleCount() == 3 + 4);
    // Bundles 1 and 2 share the split root edge 0-1 and gain its point; bundle 3 only touches.
    CHECK(partial.bundleArity(4) == 5);
    CHECK(partial.bundleArity(5) == 5);
    CHECK(partial.bundleArity(6) == 4);
}

TEST_CASE("subdivision gives the same mesh with one thread and with all")
{
    HairMesh a = gridMesh(12, 9);
    addLayers(a, 4);
    HairMesh b = a;
    const int threads = maxThreads();
    setMaxThreads(1);
    subdivideAll(a, SubdivScheme::CatmullClark, 2);
    setMaxThreads(threads);
    subdivideAll(b, SubdivScheme::CatmullClark, 2);
    CHECK(a.hash() == b.hash());
}

// Layers are refined once per run of copies and their positions computed several layers at a
// time, in place when ids step uniformly (Face Extrude) and through buffers otherwise (after a
// layer insert); every layer must still follow the rules on its own.
TEST_CASE("Catmull-Clark on a long run of layers follows the rules on every layer")
{
    HairMesh m = gridMesh(5, 4);
    addLayers(m, 11); // 12 layers, one run: more layers than one pass takes
    for (int variant = 0; variant < 2; ++variant) {
        HairMesh before = m;
        if (variant == 1) {
            // New ids in the middle of the run's layers: not a uniform step any more.
            std::vector<int32_t> one = {3 * 12 + 5}; // bundle 3, layer 5
            layerInsert(before, one);
        }
        HairMesh after = before;
        SubdivBundleMap bmap;
        subdivideAll(after, SubdivScheme::CatmullClark, 1, &bmap);
        requireValid(after);
        std::vector<Vec3> P(before.positions().begin(), before.positions().end());
        const auto pos = after.positions();
        for (int32_t k = 0; k < before.layerCount(); ++k) {
            LayerMesh l = layerMesh(before, k);
            CatmullClarkRef ref = catmullClark(P, l);
            for (std::size_t fi = 0; fi < l.faces.size(); ++fi) {
                const auto& c = l.faces[fi];
                for (int32_t i = 0; i < 4; ++i) {
                    auto cf = after.bundleFace(bmap.offsets[l.bundles[fi]] + i, k);
                    INFO("variant " << variant << ", layer " << k << ", face " << fi);
                    REQUIRE(dist(pos[cf[0]], ref.vertexPoints[c[i]]) < kTol);
                    REQUIRE(dist(pos[cf[1]], ref.edgePoints[edge(c[i], c[(i + 1) % 4])]) < kTol);
                    REQUIRE(dist(pos[cf[2]], ref.facePoints[fi]) < kTol);
                }
            }
        }
    }
}

TEST_CASE("subdivision gives the same mesh and maps with 1, 2 and 3 threads")
{
    // A long run (in place), a renumbered one (buffers), partial selections (scratch children,
    // midpoints) and Loop.
    std::vector<HairMesh> meshes;
    meshes.push_back(gridMesh(12, 9));
    addLayers(meshes.back(), 11);
    meshes.push_back(meshes.back());
    {
        std::vector<int32_t> one = {5 * 12 + 4}; // bundle 5, layer 4
        layerInsert(meshes.back(), one);
    }
    const int threads = maxThreads();
    for (std::size_t mi = 0; mi < meshes.size(); ++mi)
        for (int part = 0; part < 2; ++part) {
            std::vector<int32_t> sel;
            for (int32_t b = 0; b < int32_t(meshes[mi].bundleCount()); ++b)
                if (part == 0 || b % 5 == 0) sel.push_back(b);
            HairMesh reference;
            EditResult referenceMaps;
            for (int t : {1, 2, 3}) {
                setMaxThreads(t);
                HairMesh m = meshes[mi];
                EditResult r = subdivide(m, SubdivScheme::CatmullClark, sel, 1);
                setMaxThreads(threads);
                if (t == 1) {
                    reference = m;
                    referenceMaps = r;
                    continue;
                }
                INFO("mesh " << mi << ", partial " << part << ", threads " << t);
                CHECK(m.hash() == reference.hash());
                CHECK(r.vertexMap == referenceMaps.vertexMap);
                CHECK(r.faceMap == referenceMaps.faceMap);
                CHECK(r.newVertices == referenceMaps.newVertices);
                CHECK(r.newFaces == referenceMaps.newFaces);
                CHECK(r.vertexOrigin == referenceMaps.vertexOrigin);
                CHECK(r.faceOrigin == referenceMaps.faceOrigin);
            }
        }
    setMaxThreads(threads);
}

TEST_CASE("strands grown on a subdivided mesh pass through the layer points")
{
    HairMesh m = cubeMesh();
    addLayers(m, 3);
    subdivideAll(m, SubdivScheme::CatmullClark, 1);
    std::vector<int32_t> sel = {0, 5, 9};
    subdivide(m, SubdivScheme::CatmullClark, sel, 1);
    requireValid(m);
    GrowOptions g;
    g.count = 400;
    g.seed = 7;
    g.synthesis.samplesPerSegment = 4;
    Strands s = hairmesh::grow(m, g);
    REQUIRE(s.strandCount() == 400);
    std::set<int32_t> bundlesHit;
    for (std::size_t i = 0; i < s.strandCount(); ++i) {
        auto lp = layerPoints(s, i, m);
        const int32_t b = s.bundleIds[i];
        bundlesHit.insert(b);
        REQUIRE(int32_t(lp.size()) == m.bundleTip(b) + 1);
        const int64_t first = s.offsets[i];
        REQUIRE(s.offsets[i + 1] - first == 4 * m.bundleTip(b) + 1);
        for (std::size_t k = 0; k < lp.size(); ++k) {
            const float* q = &s.points[3 * (first + 4 * int64_t(k))];
            CHECK(dist(Vec3(q[0], q[1], q[2]), lp[k]) < 1e-5);
        }
        // The layer point is the weighted corner combination on the subdivided bundle.
        Vec3 p0(0.0);
        auto f0 = m.bundleFace(b, 0);
        for (int32_t j = 0; j < m.bundleArity(b); ++j)
            p0 += s.weights[s.weightOffsets[i] + j] * m.positions()[f0[j]];
        CHECK(dist(p0, lp[0]) < 1e-9);
    }
    CHECK(bundlesHit.size() == m.bundleCount()); // every bundle grew strands
}

TEST_CASE("refusals leave the mesh unchanged")
{
    HairMesh quads = cubeMesh();
    addLayers(quads, 2);
    HairMesh tris = octahedronMesh();
    addLayers(tris, 2);
    auto expectRefusal = [](HairMesh& m, SubdivScheme s, std::vector<int32_t> sel, int32_t levels,
                            ErrorCode code, const std::string& text) {
        const uint64_t h = m.hash();
        const uint64_t rev = m.topologyRevision();
        try {
            subdivide(m, s, sel, levels);
            FAIL("no error");
        } catch (const Error& e) {
            INFO(e.what());
            CHECK(e.code() == code);
            CHECK(std::string(e.what()).find(text) != std::string::npos);
        }
        CHECK(m.hash() == h);
        CHECK(m.topologyRevision() == rev);
    };
    expectRefusal(quads, SubdivScheme::Loop, {0}, 1, ErrorCode::InvalidOperation,
                  "Loop subdivision needs triangles");
    expectRefusal(quads, SubdivScheme::CatmullClark, {6}, 1, ErrorCode::InvalidArgument,
                  "bundle 6 does not exist");
    expectRefusal(quads, SubdivScheme::CatmullClark, {-1}, 1, ErrorCode::InvalidArgument,
                  "does not exist");
    expectRefusal(quads, SubdivScheme::CatmullClark, {1, 1}, 1, ErrorCode::InvalidArgument,
                  "selected twice");
    expectRefusal(quads, SubdivScheme::CatmullClark, {}, 1, ErrorCode::InvalidArgument,
                  "no bundles");
    expectRefusal(quads, SubdivScheme::CatmullClark, {0}, 0, ErrorCode::InvalidArgument, "levels");
    expectRefusal(quads, SubdivScheme::CatmullClark, {0}, 7, ErrorCode::InvalidArgument, "levels");
    expectRefusal(quads, SubdivScheme(5), {0}, 1, ErrorCode::InvalidArgument, "unknown scheme");

    // A mixed mesh: a triangle next to a quad. Loop on the triangle is refused because the quad
    // shares its vertices; Catmull-Clark on both works.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0.5, 0}};
    std::vector<int32_t> idx = {0, 1, 2, 3, 1, 4, 2}, sizes = {4, 3};
    HairMesh mixed = HairMesh::fromPolygons(p, sizes, idx);
    addLayers(mixed, 1);
    expectRefusal(mixed, SubdivScheme::Loop, {1}, 1, ErrorCode::InvalidOperation,
                  "around the selected bundles");
    expectRefusal(mixed, SubdivScheme::Loop, {0, 1}, 1, ErrorCode::InvalidOperation,
                  "bundle 0 has faces of 4");
    // Loop on an all-triangle mesh, but the second level meets the quads the first level left
    // in the ring of a partial selection.
    HairMesh big = octahedronMesh();
    std::vector<int32_t> one = {0};
    {
        HairMesh copy = big;
        REQUIRE_NOTHROW(subdivide(copy, SubdivScheme::Loop, one, 1));
        requireValid(copy);
    }
    expectRefusal(big, SubdivScheme::Loop, {0}, 2, ErrorCode::InvalidOperation,
                  "Loop subdivision needs triangles");

    // A non-finite position in the selection's neighbourhood.
    HairMesh nan = cubeMesh();
    addLayers(nan, 1);
    nan.positions()[3].y = std::nan("");
    expectRefusal(nan, SubdivScheme::CatmullClark, {0, 1, 2, 3, 4, 5}, 1,
                  ErrorCode::InvalidArgument, "non-finite");

    HairMesh ok = mixed;
    subdivideAll(ok, SubdivScheme::CatmullClark, 1);
    requireValid(ok);
    REQUIRE(ok.bundleCount() == 7);
}

TEST_CASE("the scheme names parse")
{
    CHECK(parseSubdivScheme("catmull-clark") == SubdivScheme::CatmullClark);
    CHECK(parseSubdivScheme("loop") == SubdivScheme::Loop);
    CHECK_THROWS_AS(parseSubdivScheme("butterfly"), Error);
}

TEST_CASE("the CLI subdivides a mesh file")
{
    HairMesh m = cubeMesh();
    addLayers(m, 2);
    const std::string in = std::string(HAIRMESH_TEST_TMP) + "/subdiv_cube.hmesh";
    const std::string out = std::string(HAIRMESH_TEST_TMP) + "/subdiv_cube_cc.hmesh";
    saveMesh(m, in);
    std::remove(out.c_str());
    const std::string cli = HAIRMESH_CLI;
    REQUIRE(std::system((cli + " subdivide " + in + " --scheme catmull-clark --levels 2 -o " + out +
                         " > /dev/null")
                            .c_str()) == 0);
    HairMesh expect = m;
    subdivideAll(expect, SubdivScheme::CatmullClark, 2);
    HairMesh got = loadMesh(out);
    CHECK(got.topologyHash() == expect.topologyHash());
    CHECK(got.bundleCount() == 6 * 16);
    for (std::size_t v = 0; v < got.vertexCount(); ++v)
        CHECK(dist(got.positions()[v], expect.positions()[v]) < 1e-12);
    // Partial, and the refusals exit with a status and write nothing.
    REQUIRE(std::system(
                (cli + " subdivide " + in + " --scheme cc --bundles 0,2 -o " + out + " > /dev/null")
                    .c_str()) == 0);
    CHECK(loadMesh(out).bundleCount() == 4 + 8);
    const std::string bad = std::string(HAIRMESH_TEST_TMP) + "/subdiv_bad.hmesh";
    std::remove(bad.c_str());
    CHECK(std::system(
              (cli + " subdivide " + in + " --scheme loop -o " + bad + " 2> /dev/null").c_str()) !=
          0);
    CHECK(std::system(
              (cli + " subdivide " + in + " --scheme cc --bundles 9 -o " + bad + " 2> /dev/null")
                  .c_str()) != 0);
    CHECK(std::system((cli + " subdivide " + in + " --scheme butterfly -o " + bad + " 2> /dev/null")
                          .c_str()) != 0);
    FILE* f = std::fopen(bad.c_str(), "rb");
    CHECK(f == nullptr);
    if (f) std::fclose(f);
}

TEST_CASE("hairmesh edit --subdivide runs with the other edits")
{
    HairMesh m = cubeMesh();
    addLayers(m, 1);
    const std::string in = std::string(HAIRMESH_TEST_TMP) + "/subdiv_edit_in.hmesh";
    const std::string out = std::string(HAIRMESH_TEST_TMP) + "/subdiv_edit_out.hmesh";
    saveMesh(m, in);
    std::remove(out.c_str());
    const std::string cli = HAIRMESH_CLI;
    REQUIRE(std::system((cli + " edit " + in +
                         " --subdivide catmull-clark:2 --subdivide 'cc bundles=0,1' -o " + out +
                         " > /dev/null")
                            .c_str()) == 0);
    HairMesh expect = m;
    subdivideAll(expect, SubdivScheme::CatmullClark, 2);
    std::vector<int32_t> sel = {0, 1};
    subdivide(expect, SubdivScheme::CatmullClark, sel, 1);
    HairMesh got = loadMesh(out);
    CHECK(got.topologyHash() == expect.topologyHash());
    CHECK(got.hash() == expect.hash());
    const std::string bad = std::string(HAIRMESH_TEST_TMP) + "/subdiv_edit_bad.hmesh";
    std::remove(bad.c_str());
    CHECK(std::system(
              (cli + " edit " + in + " --subdivide loop -o " + bad + " 2> /dev/null").c_str()) !=
          0);
    CHECK(std::system(
              (cli + " edit " + in + " --subdivide cc:x -o " + bad + " 2> /dev/null").c_str()) !=
          0);
    FILE* f = std::fopen(bad.c_str(), "rb");
    CHECK(f == nullptr);
    if (f) std::fclose(f);
}

TEST_CASE("subdivision keeps the units and gives each bundle's group to its children")
{
    for (SubdivScheme s : {SubdivScheme::CatmullClark, SubdivScheme::Loop}) {
        HairMesh m = s == SubdivScheme::Loop ? octahedronMesh() : cubeMesh();
        addLayers(m, 1);
        const int32_t B = int32_t(m.bundleCount());
        std::vector<int32_t> ids(B);
        for (int32_t b = 0; b < B; ++b)
            ids[b] = b % 3 - 1; // -1, 0, 1, -1, ...
        m.setGroups({"front", "back"}, ids);
        m.setUnits(Units::Inches);
        SubdivBundleMap map;
        subdivideAll(m, s, 2, &map);
        requireValid(m);
        CHECK(m.units() == Units::Inches);
        CHECK(m.groupNames() == std::vector<std::string>{"front", "back"});
        REQUIRE(m.bundleGroups().size() == m.bundleCount());
        for (int32_t b = 0; b < B; ++b)
            for (int32_t c = map.offsets[b]; c < map.offsets[b + 1]; ++c)
                REQUIRE(m.bundleGroups()[c] == ids[b]);
    }
}

TEST_CASE("subdivide: the memory of many levels is estimated first and refused past the budget",
          "[subdiv][memory]")
{
    // 20 x 20 quads, 3 layers: 6 levels would be 4^6 = 4096 times the corners. With a budget
    // below the estimate the call refuses with the figure and leaves the mesh as it was.
    HairMesh m = fixtures::gridMesh(20, 20, [](int i, int j) {
        return Vec3{double(i), double(j), 0};
    });
    fixtures::extrudeTranslated(m, 3, Vec3{0, 0, 1});
    const uint64_t before = m.hash();
    const double corners = double(m.corners().size()) * std::pow(4.0, 6);
    setMemoryBudget(uint64_t(corners * 16.0)); // less than the corners alone, twice over
    try {
        subdivideAll(m, SubdivScheme::CatmullClark, 6);
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::OutOfMemory);
        CHECK(std::string(e.what()).find("subdivide: 6 levels of 400 bundles would need ") == 0);
    }
    setMemoryBudget(0);
    CHECK(m.hash() == before);
    // One level fits the default budget and gives 4 times the corners of each face.
    const std::size_t c0 = m.corners().size();
    subdivideAll(m, SubdivScheme::CatmullClark, 1);
    CHECK(m.corners().size() == 4 * c0);
}
