// SPDX-License-Identifier: Apache-2.0
// mesh.hpp: the hair mesh, validate(), classification, Face Extrude.
#include <catch2/catch.hpp>

#include <fixtures/grid.hpp>
#include <hairmesh/mesh.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using namespace hairmesh;

namespace {

// An nx x ny grid of unit quads on z = 0, counter-clockwise seen from +z.
HairMesh grid(int nx, int ny)
{
    return fixtures::gridMesh(nx, ny, [](int x, int y) { return Vec3(x, y, 0); });
}

bool anyContains(const std::vector<std::string>& msgs, const std::string& what)
{
    return std::any_of(msgs.begin(), msgs.end(),
                       [&](const std::string& m) { return m.find(what) != std::string::npos; });
}

std::string descriptorError(const MeshDescriptor& d)
{
    try {
        HairMesh::fromDescriptor(d);
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::InvalidMesh);
        return e.what();
    }
    return "";
}

// Two quads sharing an edge, extruded once by +z: the reference for descriptor edits.
MeshDescriptor twoQuadsOneLayer()
{
    MeshDescriptor d;
    for (int l = 0; l < 2; ++l)
        for (int i = 0; i < 6; ++i) d.positions.push_back(Vec3(i % 3, i / 3, l));
    d.parents = {-1, -1, -1, -1, -1, -1, 0, 1, 2, 3, 4, 5};
    d.bundleArity = {4, 4};
    d.bundleTip = {1, 1};
    d.corners = {0, 1, 4, 3, 6, 7, 10, 9, 1, 2, 5, 4, 7, 8, 11, 10};
    return d;
}

} // namespace

TEST_CASE("mesh: polygons of any arity make the root layer", "[mesh]")
{
    // A triangle, a quad and a concave hexagon side by side; vertex 9 is unused and dropped.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {4, 0, 0},
                           {4, 2, 0}, {3, 2, 0}, {3, 1, 0}, {9, 9, 9}, {2, 1, 0}};
    std::vector<int32_t> sizes = {3, 4, 6};
    std::vector<int32_t> idx = {0, 1, 2, 1, 4, 10, 3, 4, 5, 6, 7, 8, 10};
    HairMesh m = HairMesh::fromPolygons({p.data(), p.size()}, {sizes.data(), sizes.size()},
                                        {idx.data(), idx.size()});
    CHECK(m.vertexCount() == 10);
    CHECK(m.bundleCount() == 3);
    CHECK(m.faceCount() == 3);
    CHECK(m.layerCount() == 1);
    CHECK(m.bundleArity(2) == 6);
    CHECK(m.validate().empty());
    CHECK(m.bundleFace(1, 0)[2] == 9);  // old vertex 10 renumbered after dropping 9
    CHECK(m.positions()[9] == Vec3(2, 1, 0));
    for (auto c : m.classifyVertices()) CHECK(c == VertexClass::Root);
}

TEST_CASE("mesh: Face Extrude by translation gives the exact topology and positions",
          "[mesh][extrude]")
{
    HairMesh m = grid(2, 1);
    REQUIRE(m.vertexCount() == 6);
    ExtrudeOptions o;
    o.mode = ExtrudeOptions::Mode::Translate;
    o.translation = Vec3(0.5, 0, 2);
    uint64_t rev = m.topologyRevision();
    auto r = m.extrudeAll(o);
    CHECK(m.topologyRevision() != rev);
    CHECK(m.vertexCount() == 12);
    CHECK(r.newVertices == std::vector<int32_t>{6, 7, 8, 9, 10, 11});
    CHECK(r.newFaces == std::vector<int32_t>{1, 3});
    for (int v = 6; v < 12; ++v) {
        CHECK(m.vertexParents()[v] >= 0);
        CHECK(m.vertexLayers()[v] == 1);
        CHECK(m.positions()[v] == m.positions()[m.vertexParents()[v]] + Vec3(0.5, 0, 2));
    }
    for (int32_t b = 0; b < 2; ++b)
        for (int i = 0; i < 4; ++i)
            CHECK(m.vertexParents()[m.bundleFace(b, 1)[i]] == m.bundleFace(b, 0)[i]);
    // The shared edge stays shared on the new layer.
    auto f0 = m.bundleFace(0, 1), f1 = m.bundleFace(1, 1);
    CHECK(f0[1] == f1[0]);
    CHECK(f0[2] == f1[3]);
    CHECK(m.validate().empty());
}

TEST_CASE("mesh: extrude along normals and explicit positions", "[mesh][extrude]")
{
    HairMesh m = grid(2, 2);
    ExtrudeOptions o;
    o.distance = 1.5;
    m.extrudeAll(o);
    for (std::size_t v = 9; v < 18; ++v) {
        Vec3 d = m.positions()[v] - m.positions()[m.vertexParents()[v]];
        CHECK(d.x == Approx(0).margin(1e-15));
        CHECK(d.y == Approx(0).margin(1e-15));
        CHECK(d.z == Approx(1.5).margin(1e-15));
    }
    // Explicit: one position per new vertex, in newVertices order (first-encounter order).
    auto tips = m.tipFaces();
    std::vector<int32_t> one = {tips[0]};
    ExtrudeOptions e;
    e.mode = ExtrudeOptions::Mode::Explicit;
    e.positions = {{0, 0, 5}, {1, 0, 5}, {1, 1, 5}, {0, 1, 5}};
    auto r = m.extrude({one.data(), 1}, e);
    REQUIRE(r.newVertices.size() == 4);
    auto f = m.faceCorners(r.newFaces[0]);
    for (int i = 0; i < 4; ++i) CHECK(m.positions()[f[i]] == e.positions[i]);
    CHECK(m.validate().empty());
}

TEST_CASE("mesh: an extrusion past the coordinate bound is refused, the mesh unchanged",
          "[mesh][extrude]")
{
    // The C API fuzz target found a translation of -7.6e307 accepted: the mesh then failed
    // its own validate() (strands are float).
    HairMesh m = grid(3, 2);
    const HairMesh before = m;
    ExtrudeOptions o;
    o.mode = ExtrudeOptions::Mode::Translate;
    o.translation = Vec3(0, 0, -7.6e307);
    CHECK_THROWS_AS(m.extrudeAll(o), Error);
    CHECK(m == before);
    o.translation = Vec3(0, 0, 0.5 * kMaxCoordinate);
    m.extrudeAll(o);
    CHECK(m.validate().empty());
}

TEST_CASE("mesh: extruding faces one at a time connects to neighbours like extruding together",
          "[mesh][extrude]")
{
    HairMesh a = grid(3, 2), b = grid(3, 2);
    ExtrudeOptions o;
    o.mode = ExtrudeOptions::Mode::Translate;
    o.translation = Vec3(0, 0, 1);
    a.extrudeAll(o);
    for (int32_t bundle = 0; bundle < int32_t(b.bundleCount()); ++bundle) {
        int32_t f = b.faceId(bundle, 0);
        b.extrude({&f, 1}, o);
    }
    CHECK(a.vertexCount() == b.vertexCount());
    // Same sharing: every layer-1 vertex used by as many faces in both meshes.
    auto useCount = [](const HairMesh& m) {
        std::vector<int> c(m.vertexCount(), 0);
        for (int32_t bundle = 0; bundle < int32_t(m.bundleCount()); ++bundle)
            for (int32_t v : m.bundleFace(bundle, 1)) c[v]++;
        std::vector<int> out;
        for (std::size_t v = 0; v < c.size(); ++v)
            if (m.vertexLayers()[v] == 1) out.push_back(c[v]);
        std::sort(out.begin(), out.end());
        return out;
    };
    CHECK(useCount(a) == useCount(b));
    // Without connecting, each face gets its own vertices: a split (still valid).
    HairMesh c = grid(3, 2);
    ExtrudeOptions split = o;
    split.connectToExisting = false;
    for (int32_t bundle = 0; bundle < int32_t(c.bundleCount()); ++bundle) {
        int32_t f = c.faceId(bundle, 0);
        c.extrude({&f, 1}, split);
    }
    CHECK(c.vertexCount() == 12 + 6 * 4);
    CHECK(c.validate().empty());
}

TEST_CASE("mesh: extrude refusals leave the mesh unchanged", "[mesh][extrude]")
{
    HairMesh m = grid(2, 1);
    ExtrudeOptions up;
    up.mode = ExtrudeOptions::Mode::Translate;
    up.translation = Vec3(0, 0, 1);
    m.extrudeAll(up);
    const HairMesh before = m;
    const uint64_t h = m.hash();
    auto expectError = [&](std::vector<int32_t> faces, const ExtrudeOptions& o, ErrorCode code,
                           const std::string& text) {
        try {
            m.extrude({faces.data(), faces.size()}, o);
            FAIL("extrude should have failed: " << text);
        } catch (const Error& e) {
            CHECK(e.code() == code);
            CHECK(std::string(e.what()).find(text) != std::string::npos);
        }
        CHECK(m.hash() == h);
        CHECK(m == before);
    };
    expectError({0}, up, ErrorCode::InvalidOperation, "face 0 is not a tip face");
    expectError({1, 1}, up, ErrorCode::InvalidArgument, "selected twice");
    expectError({7}, up, ErrorCode::InvalidArgument, "face 7 does not exist");
    expectError({-1}, up, ErrorCode::InvalidArgument, "does not exist");
    expectError({}, up, ErrorCode::InvalidArgument, "no faces");
    ExtrudeOptions nan = up;
    nan.translation.x = std::numeric_limits<double>::quiet_NaN();
    expectError({1}, nan, ErrorCode::InvalidArgument, "not finite");
    ExtrudeOptions ex;
    ex.mode = ExtrudeOptions::Mode::Explicit;
    ex.positions = {{0, 0, 0}};
    expectError({1}, ex, ErrorCode::InvalidArgument,
                "1 explicit positions given for 4 new vertices");
    ExtrudeOptions d;
    d.distance = std::numeric_limits<double>::infinity();
    expectError({1}, d, ErrorCode::InvalidArgument, "distance is not finite");
}

TEST_CASE("mesh: classification of external and internal vertices (paper 3.3)", "[mesh][classify]")
{
    HairMesh m = grid(3, 3);  // 16 root vertices, 4 of them interior to the grid
    ExtrudeOptions up;
    up.mode = ExtrudeOptions::Mode::Translate;
    up.translation = Vec3(0, 0, 1);
    m.extrudeAll(up);
    m.extrudeAll(up);
    auto cls = m.classifyVertices();
    int root = 0, ext = 0, in = 0;
    for (std::size_t v = 0; v < cls.size(); ++v) {
        const Vec3& p = m.positions()[v];
        int layer = m.vertexLayers()[v];
        bool gridInterior = p.x > 0.5 && p.x < 2.5 && p.y > 0.5 && p.y < 2.5;
        VertexClass expect = layer == 0 ? VertexClass::Root
                             : (layer == 1 && gridInterior) ? VertexClass::Internal
                                                            : VertexClass::External;
        CHECK(cls[v] == expect);
        (cls[v] == VertexClass::Root ? root : cls[v] == VertexClass::External ? ext : in)++;
    }
    CHECK(root == 16);
    CHECK(in == 4);
    CHECK(ext == 28);
    auto mask = m.externalMask();
    CHECK(std::count(mask.begin(), mask.end(), 0) == 4);

    // Where a neighbour ends, the side of the continuing bundle is outer surface: extrude only
    // the centre face once more; the layer-2 vertices around it stay external, and the centre
    // face's layer-2 vertices are no longer tip vertices of the mesh but still on its surface.
    int32_t centre = m.faceId(4, 2);
    m.extrude({&centre, 1}, up);
    cls = m.classifyVertices();
    for (std::size_t v = 0; v < cls.size(); ++v)
        if (m.vertexLayers()[v] >= 2) CHECK(cls[v] == VertexClass::External);
}

TEST_CASE("validate: every kind of violation is reported", "[mesh][validate]")
{
    MeshDescriptor good = twoQuadsOneLayer();
    REQUIRE(HairMesh::fromDescriptor(good).validate().empty());

    SECTION("non-finite position")
    {
        HairMesh m = HairMesh::fromDescriptor(good);
        m.positions()[7].y = std::numeric_limits<double>::quiet_NaN();
        auto msgs = m.validate();
        REQUIRE(msgs.size() == 1);
        CHECK(msgs[0].find("vertex 7 has a non-finite position") != std::string::npos);
        MeshDescriptor d = good;
        d.positions[2].z = std::numeric_limits<double>::infinity();
        CHECK(descriptorError(d).find("vertex 2 has a non-finite position") != std::string::npos);
    }
    SECTION("corner/parent agreement (one-to-many map)")
    {
        MeshDescriptor d = good;
        d.parents[7] = 0;  // vertex 7 is corner 1 above corner 1 = vertex 1
        CHECK(descriptorError(d).find("corner 1 on layer 1 is vertex 7, whose parent is 0, but "
                                      "corner 1 on layer 0 is vertex 1") != std::string::npos);
    }
    SECTION("face correspondence: a corner on the wrong layer")
    {
        MeshDescriptor d = good;
        d.corners[4] = 3;  // bundle 0, layer 1, corner 0 -> a root vertex
        CHECK(descriptorError(d).find(
                  "bundle 0, layer 1: corner 0 is vertex 3, which lies on layer 0") !=
              std::string::npos);
    }
    SECTION("repeated corner")
    {
        MeshDescriptor d = good;
        d.corners[2] = 0;
        CHECK(descriptorError(d).find("bundle 0, layer 0: vertex 0 is repeated") !=
              std::string::npos);
    }
    SECTION("degenerate root face")
    {
        MeshDescriptor d = good;
        d.positions[4] = d.positions[1];
        d.positions[3] = d.positions[0];
        CHECK(descriptorError(d).find("bundle 0: its root face has zero area") !=
              std::string::npos);
    }
    SECTION("faces that share a vertex above the root without being neighbours there")
    {
        // Two separate triangles whose layer-1 faces share a vertex.
        MeshDescriptor d;
        d.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0},
                       {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {5, 1, 1}, {6, 0, 1}};
        d.parents = {-1, -1, -1, -1, -1, -1, 0, 1, 2, 5, 4};
        d.bundleArity = {3, 3};
        d.bundleTip = {1, 1};
        d.corners = {0, 1, 2, 6, 7, 8, 3, 4, 5, 7, 10, 9};  // vertex 7 also used by bundle 1
        std::string e = descriptorError(d);
        CHECK(
            e.find(
                "bundles 0 and 1 share vertex 7 on layer 1 but their root faces share no vertex") !=
            std::string::npos);
        CHECK(e.find("whose parent is 1, but corner 0 on layer 0 is vertex 3") !=
              std::string::npos);
    }
    SECTION("unused vertex, bad parent, cycles")
    {
        MeshDescriptor d = good;
        d.positions.push_back(Vec3(9, 9, 9));
        d.parents.push_back(-1);
        CHECK(descriptorError(d).find("vertex 12 is used by no face") != std::string::npos);
        d = good;
        d.parents[6] = 42;
        CHECK(descriptorError(d).find("vertex 6 has parent 42, which does not exist") !=
              std::string::npos);
        d = good;
        d.parents[6] = 7;
        d.parents[7] = 6;
        CHECK(descriptorError(d).find("cycle") != std::string::npos);
    }
    SECTION("descriptor shape errors")
    {
        MeshDescriptor d = good;
        d.corners.pop_back();
        CHECK_THROWS_WITH(HairMesh::fromDescriptor(d),
                          Catch::Contains("bundles need 16 corners but 15 are given"));
        d = good;
        d.bundleArity[0] = 2;
        CHECK_THROWS_WITH(HairMesh::fromDescriptor(d), Catch::Contains("bundle 0 has arity 2"));
        d = good;
        d.parents.pop_back();
        CHECK_THROWS_AS(HairMesh::fromDescriptor(d), Error);
    }
}

TEST_CASE("mesh: snapshot, equality, hashes and queries", "[mesh]")
{
    HairMesh m = grid(2, 2);
    HairMesh snap = m;
    CHECK(snap == m);
    CHECK(snap.hash() == m.hash());
    m.positions()[0].x += 1e-12;
    CHECK(snap != m);
    CHECK(snap.topologyHash() == m.topologyHash());
    CHECK(snap.hash() != m.hash());
    m = snap;
    CHECK(m == snap);
    m.extrudeAll();
    CHECK(m.topologyHash() != snap.topologyHash());
    CHECK(m.rootVertex(int32_t(m.vertexCount()) - 1) == 8);
    CHECK(m.face(m.faceId(3, 1)).bundle == 3);
    CHECK(m.face(m.faceId(3, 1)).layer == 1);
    CHECK(m.isTipFace(m.faceId(3, 1)));
    CHECK_FALSE(m.isTipFace(m.faceId(3, 0)));
    CHECK_THROWS_WITH(m.bundleFace(3, 2), Catch::Contains("bundle 3 has no face on layer 2"));
    CHECK_THROWS_WITH(m.bundleArity(99), Catch::Contains("bundle 99 does not exist"));
    CHECK_THROWS_WITH(m.rootVertex(-3), Catch::Contains("vertex -3 does not exist"));
    MeshDescriptor d = m.descriptor();
    CHECK(HairMesh::fromDescriptor(d) == m);
}

TEST_CASE("mesh: the public read-only spans agree with the per-bundle queries", "[mesh]")
{
    HairMesh m = grid(3, 2);
    m.extrudeAll();
    const std::vector<int32_t> one = {m.faceId(1, 1)};
    m.extrude({one.data(), one.size()});
    const MeshDescriptor d = m.descriptor();
    CHECK(std::vector<int32_t>(m.bundleArities().begin(), m.bundleArities().end()) ==
          d.bundleArity);
    CHECK(std::vector<int32_t>(m.bundleTips().begin(), m.bundleTips().end()) == d.bundleTip);
    CHECK(std::vector<int32_t>(m.corners().begin(), m.corners().end()) == d.corners);
    REQUIRE(m.faceOffsets().size() == m.bundleCount() + 1);
    REQUIRE(m.cornerOffsets().size() == m.bundleCount() + 1);
    CHECK(std::size_t(m.faceOffsets()[m.bundleCount()]) == m.faceCount());
    CHECK(std::size_t(m.cornerOffsets()[m.bundleCount()]) == m.cornerCount());
    for (int32_t b = 0; b < int32_t(m.bundleCount()); ++b)
        for (int32_t l = 0; l <= m.bundleTip(b); ++l) {
            CHECK(m.faceOffsets()[b] + l == m.faceId(b, l));
            const Span<const int32_t> f = m.bundleFace(b, l);
            CHECK(f.data() ==
                  m.corners().data() + m.cornerOffsets()[b] + int64_t(l) * m.bundleArity(b));
        }
}

TEST_CASE("mesh: positionsRevision changes with every possible change of positions", "[mesh]")
{
    HairMesh m = grid(2, 2);
    const HairMesh& cm = m;
    const uint64_t r0 = m.positionsRevision();
    (void)cm.positions();
    CHECK(m.positionsRevision() == r0);  // read-only access is no change
    m.positions()[0].x += 0.5;
    const uint64_t r1 = m.positionsRevision();
    CHECK(r1 != r0);
    m.tagPositionsChanged();
    const uint64_t r2 = m.positionsRevision();
    CHECK(r2 != r1);
    HairMesh copy = m;
    CHECK(copy.positionsRevision() == r2);  // a copy has the same positions
    m.extrudeAll();
    CHECK(m.positionsRevision() != r2);
    // swapPositions: same length only; a refusal changes nothing.
    std::vector<Vec3> other(m.vertexCount(), Vec3(1.0));
    const std::vector<Vec3> before(cm.positions().begin(), cm.positions().end());
    const uint64_t r3 = m.positionsRevision();
    std::vector<Vec3> shorter(3, Vec3(0.0));
    CHECK_THROWS_AS(m.swapPositions(shorter), Error);
    CHECK(m.positionsRevision() == r3);
    CHECK(std::vector<Vec3>(cm.positions().begin(), cm.positions().end()) == before);
    m.swapPositions(other);
    CHECK(m.positionsRevision() != r3);
    CHECK(other == before);
    CHECK(cm.positions()[0] == Vec3(1.0));
}

TEST_CASE("mesh: units and groups are metadata kept by copies, descriptors and extrusion", "[mesh]")
{
    // The unit table against the definitions of the units.
    CHECK(metresPerUnit(Units::Millimetres) == 0.001);
    CHECK(metresPerUnit(Units::Centimetres) == 0.01);
    CHECK(metresPerUnit(Units::Metres) == 1.0);
    CHECK(metresPerUnit(Units::Inches) == 0.0254);
    CHECK(metresPerUnit(Units::None) == 0.0);
    for (Units u :
         {Units::None, Units::Millimetres, Units::Centimetres, Units::Metres, Units::Inches})
        CHECK(parseUnits(unitsName(u)) == u);
    CHECK(parseUnits("centimeters") == Units::Centimetres);
    CHECK_THROWS_WITH(parseUnits("furlong"), Catch::Contains("choose none, mm, cm, m or in"));

    HairMesh m = grid(3, 2);  // 6 bundles
    CHECK(m.units() == Units::None);
    CHECK(m.groupNames().empty());
    CHECK(m.bundleGroups().empty());
    m.setUnits(Units::Centimetres);
    m.setGroups({"left", "right"}, {0, 0, 1, 1, 1, -1});
    CHECK(m.groupBundles("left") == std::vector<int32_t>{0, 1});
    CHECK(m.groupBundles("right") == std::vector<int32_t>{2, 3, 4});
    CHECK_THROWS_WITH(m.groupBundles("top"), Catch::Contains("no group named 'top'"));
    CHECK(m.validate().empty());

    // Refusals name the problem and change nothing.
    const std::vector<int32_t> ids(m.bundleGroups().begin(), m.bundleGroups().end());
    CHECK_THROWS_WITH(m.setGroups({"a"}, {0, 0, 0}),
                      Catch::Contains("3 bundle groups for 6 bundles"));
    CHECK_THROWS_WITH(m.setGroups({"a"}, {0, 0, 0, 0, 0, 1}),
                      Catch::Contains("bundle 5 has group 1"));
    CHECK_THROWS_WITH(m.setGroups({"a", ""}, {0, 0, 0, 0, 0, 0}), Catch::Contains("empty name"));
    CHECK_THROWS_WITH(m.setGroups({"a", "a"}, {0, 0, 0, 0, 0, 0}),
                      Catch::Contains("'a' is repeated"));
    CHECK_THROWS_AS(m.setUnits(Units(9)), Error);
    CHECK(m.units() == Units::Centimetres);
    CHECK(m.groupNames() == std::vector<std::string>{"left", "right"});
    CHECK(std::vector<int32_t>(m.bundleGroups().begin(), m.bundleGroups().end()) == ids);

    HairMesh copy = m;
    CHECK(copy.units() == Units::Centimetres);
    CHECK(copy.groupNames() == m.groupNames());
    const MeshDescriptor d = m.descriptor();
    CHECK(d.units == Units::Centimetres);
    CHECK(d.bundleGroups == ids);
    HairMesh back = HairMesh::fromDescriptor(d);
    CHECK(back.units() == Units::Centimetres);
    CHECK(back.groupNames() == m.groupNames());
    CHECK(std::vector<int32_t>(back.bundleGroups().begin(), back.bundleGroups().end()) == ids);
    MeshDescriptor bad = d;
    bad.bundleGroups[0] = 7;
    CHECK_THROWS_WITH(HairMesh::fromDescriptor(bad), Catch::Contains("bundle 0 has group 7"));

    // Face Extrude keeps bundles, so it keeps their groups; so does a move.
    m.extrudeAll();
    m.extrudeAll();
    CHECK(m.units() == Units::Centimetres);
    CHECK(std::vector<int32_t>(m.bundleGroups().begin(), m.bundleGroups().end()) == ids);
    HairMesh moved = std::move(m);
    CHECK(moved.units() == Units::Centimetres);
    CHECK(moved.groupBundles("right") == std::vector<int32_t>{2, 3, 4});
    // Removing the groups.
    moved.setGroups({}, {});
    CHECK(moved.groupNames().empty());
    CHECK(moved.bundleGroups().empty());
}

TEST_CASE("descriptor: counts whose products would overflow are refused, never used", "[mesh]")
{
    // Issue 13's crash: 5 bundles whose arity x (tip + 1) products wrap around to the 12
    // corners given once summed in 64 bits (arities and tips near INT32_MAX).
    MeshDescriptor d;
    for (int i = 0; i < 4; ++i) {
        d.positions.push_back(Vec3(i % 2, i / 2, 0));
        d.parents.push_back(-1);
    }
    d.bundleArity.assign(5, INT32_MAX - 1);
    d.bundleTip.assign(5, INT32_MAX - 1);
    d.corners.assign(12, 0);
    try {
        HairMesh::fromDescriptor(d);
        FAIL("the descriptor was accepted");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::InvalidMesh);
        CHECK(std::string(e.what()).find("bundles 0 to 0 already need") != std::string::npos);
    }
    // Many small bundles whose face count passes 2^31 - 1 in all.
    MeshDescriptor f;
    f.positions = d.positions;
    f.parents = d.parents;
    f.bundleArity.assign(3, 3);
    f.bundleTip.assign(3, INT32_MAX - 10);
    f.corners.assign(std::size_t(1) << 10, 0);
    CHECK_THROWS_AS(HairMesh::fromDescriptor(f), Error);
}
