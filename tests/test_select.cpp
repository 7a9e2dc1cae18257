// SPDX-License-Identifier: Apache-2.0
// select.hpp: selection contents against brute-force filters written here, grow and shrink
// against hand-counted rings on the layered grid (fixtures/grid.hpp).
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/select.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <climits>
#include <functional>
#include <set>

using namespace hairmesh;
using fixtures::gridVertex;

namespace {

HairMesh grid(int nx, int ny, int layers)
{
    return HairMesh::fromDescriptor(fixtures::gridDescriptor(nx, ny, layers));
}

std::vector<int32_t> all(std::size_t n, const std::function<bool(int32_t)>& keep)
{
    std::vector<int32_t> out;
    for (std::size_t i = 0; i < n; ++i)
        if (keep(int32_t(i))) out.push_back(int32_t(i));
    return out;
}

} // namespace

TEST_CASE("select: vertices by id, layer, sphere, box match brute force", "[select]")
{
    const HairMesh m = grid(3, 2, 2);
    SelectQuery q;
    q.ids = std::vector<int32_t>{5, 2, 5, 30};
    CHECK(selectVertices(m, q) == std::vector<int32_t>{2, 5, 30});
    q.ids = std::vector<int32_t>{int32_t(m.vertexCount())};
    CHECK_THROWS_AS(selectVertices(m, q), Error);

    SelectQuery layer;
    layer.layers = std::vector<int32_t>{1};
    const auto layers = m.vertexLayers();
    CHECK(selectVertices(m, layer) ==
          all(m.vertexCount(), [&](int32_t v) { return layers[std::size_t(v)] == 1; }));

    SelectQuery s;
    s.sphere = SelectSphere{Vec3(1.2, 0.8, 1.1), 1.3};
    const auto pos = m.positions();
    const auto inSphere = [&](int32_t v) {
        return glm::distance(pos[std::size_t(v)], Vec3(1.2, 0.8, 1.1)) <= 1.3;
    };
    const auto expected = all(m.vertexCount(), inSphere);
    CHECK(!expected.empty());
    CHECK(selectVertices(m, s) == expected);

    // Intersection of criteria: the sphere and a box.
    s.box = SelectBox{Vec3(0.5, -1, -1), Vec3(5, 5, 1.5)};
    CHECK(selectVertices(m, s) == all(m.vertexCount(), [&](int32_t v) {
              const Vec3 p = pos[std::size_t(v)];
              return inSphere(v) && p.x >= 0.5 && p.z <= 1.5;
          }));

    SelectQuery bad;
    bad.box = SelectBox{Vec3(1, 0, 0), Vec3(0, 1, 1)};
    CHECK_THROWS_AS(selectVertices(m, bad), Error);
    bad = {};
    bad.sphere = SelectSphere{Vec3(0), -1};
    CHECK_THROWS_AS(selectVertices(m, bad), Error);
}

TEST_CASE("select: vertex classes on the layered grid", "[select]")
{
    // 3 x 2 cells, layers 0..2: on layer 1 the two vertices not on the grid's border are the
    // only internal ones; the tip layer is all external.
    const HairMesh m = grid(3, 2, 2);
    SelectQuery q;
    q.classes = SelectInternal;
    CHECK(selectVertices(m, q) ==
          std::vector<int32_t>{gridVertex(3, 2, 1, 1, 1), gridVertex(3, 2, 2, 1, 1)});
    q.classes = SelectTip;
    const auto layers = m.vertexLayers();
    CHECK(selectVertices(m, q) ==
          all(m.vertexCount(), [&](int32_t v) { return layers[std::size_t(v)] == 2; }));
    q.classes = SelectRoot;
    CHECK(selectVertices(m, q).size() == 12);
    q.classes = SelectExternal;
    CHECK(selectVertices(m, q).size() == 12 + 10); // tip layer + layer 1's border
    q.classes = SelectInternal | SelectRoot;
    CHECK(selectVertices(m, q).size() == 14);
}

TEST_CASE("select: groups and faces", "[select]")
{
    HairMesh m = grid(3, 2, 2);
    m.setGroups({"front", "back"}, {0, 0, 1, -1, -1, 1});
    SelectQuery q;
    q.groups = {"back"};
    std::set<int32_t> expected;
    for (int32_t b : {2, 5})
        for (int32_t k = 0; k <= 2; ++k)
            for (int32_t v : m.bundleFace(b, k))
                expected.insert(v);
    CHECK(selectVertices(m, q) == std::vector<int32_t>(expected.begin(), expected.end()));
    std::vector<int32_t> faces;
    for (int32_t b : {2, 5})
        for (int32_t k = 0; k <= 2; ++k)
            faces.push_back(m.faceId(b, k));
    std::sort(faces.begin(), faces.end());
    CHECK(selectFaces(m, q) == faces);
    q.groups = {"nope"};
    CHECK_THROWS_AS(selectFaces(m, q), Error);

    SelectQuery tips;
    tips.classes = SelectTip;
    CHECK(selectFaces(m, tips) == m.tipFaces());
    tips.classes = SelectInternal;
    CHECK_THROWS_AS(selectFaces(m, tips), Error);

    // Faces by layer and by the centroid in a box.
    SelectQuery lb;
    lb.layers = std::vector<int32_t>{1};
    lb.box = SelectBox{Vec3(0, 0, 0), Vec3(2, 1, 5)};
    std::vector<int32_t> want;
    for (int32_t f = 0; f < int32_t(m.faceCount()); ++f) {
        const FaceRef r = m.face(f);
        Vec3 c(0.0);
        for (int32_t v : m.faceCorners(f))
            c += m.positions()[std::size_t(v)];
        c /= 4.0;
        if (r.layer == 1 && c.x <= 2 && c.y <= 1) want.push_back(f);
    }
    CHECK(want.size() == 2);
    CHECK(selectFaces(m, lb) == want);
}

TEST_CASE("select: grow and shrink by adjacency", "[select]")
{
    const HairMesh m = grid(3, 2, 2);
    const int32_t v0 = gridVertex(3, 2, 0, 0, 0);
    const int32_t one[] = {v0};
    // A corner of the root layer: its two edge neighbours and its child.
    CHECK(growVertexSelection(m, {one, 1}, 1) == std::vector<int32_t>{v0, gridVertex(3, 2, 1, 0, 0),
                                                                      gridVertex(3, 2, 0, 1, 0),
                                                                      gridVertex(3, 2, 0, 0, 1)});
    // Two rings: every vertex within two edges (graph distance by brute force here).
    std::vector<int32_t> two;
    for (int l = 0; l <= 2; ++l)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 3; ++i)
                if (i + j + l <= 2) two.push_back(gridVertex(3, 2, i, j, l));
    std::sort(two.begin(), two.end());
    CHECK(growVertexSelection(m, {one, 1}, 2) == two);

    // Layers 0 and 1 shrink to layer 0: layer 1 touches the unselected tip layer.
    const auto layers = m.vertexLayers();
    auto low = all(m.vertexCount(), [&](int32_t v) { return layers[std::size_t(v)] <= 1; });
    CHECK(growVertexSelection(m, {low.data(), low.size()}, -1) ==
          all(m.vertexCount(), [&](int32_t v) { return layers[std::size_t(v)] == 0; }));
    auto every = all(m.vertexCount(), [](int32_t) { return true; });
    CHECK(growVertexSelection(m, {every.data(), every.size()}, -3) == every);

    // Faces: root face 0 grows to the root faces sharing a corner with it and its prism's top.
    const int32_t f0[] = {m.faceId(0, 0)};
    std::vector<int32_t> want{m.faceId(0, 1)};
    for (int32_t b = 0; b < int32_t(m.bundleCount()); ++b) {
        auto a = m.bundleFace(0, 0), c = m.bundleFace(b, 0);
        bool share = false;
        for (int32_t x : a)
            share = share || std::find(c.begin(), c.end(), x) != c.end();
        if (share) want.push_back(m.faceId(b, 0));
    }
    std::sort(want.begin(), want.end());
    CHECK(want.size() == 5); // itself, bundles 1, 3, 4 and its layer-1 face
    CHECK(growFaceSelection(m, {f0, 1}, 1) == want);
    CHECK(growFaceSelection(m, {want.data(), want.size()}, -1) == std::vector<int32_t>{f0[0]});
    CHECK(faceVertices(m, {f0, 1}) == std::vector<int32_t>{0, 1, 4, 5});
}

TEST_CASE("select: a huge step count stops once nothing changes", "[select]")
{
    const HairMesh m = grid(3, 2, 2);
    const int32_t one[] = {0};
    const auto every = growVertexSelection(m, {one, 1}, INT32_MAX);
    CHECK(every.size() == m.vertexCount());
    CHECK(growVertexSelection(m, {one, 1}, INT32_MIN).empty());
}
