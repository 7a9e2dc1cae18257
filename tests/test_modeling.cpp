// SPDX-License-Identifier: Apache-2.0
// modeling.hpp: soft weights against the falloff formulas and brute-force distances, moves
// against a direct move-and-relax, path extrusion against the curve, mirror symmetry, keep-out
// against a sphere's signed distance, and transactional failures.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/modeling.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

using namespace hairmesh;
using fixtures::gridVertex;

namespace {

HairMesh grid(int nx, int ny, int layers)
{
    return HairMesh::fromDescriptor(fixtures::gridDescriptor(nx, ny, layers));
}

// The falloff curves as docs/modeling.md writes them, x = d / r.
double formula(Falloff c, double x)
{
    if (x >= 1) return 0;
    switch (c) {
    case Falloff::Smooth:
        return std::pow(1 - x * x, 2);
    case Falloff::Blender:
        return 3 * std::pow(1 - x, 2) - 2 * std::pow(1 - x, 3);
    case Falloff::Linear:
        return 1 - x;
    case Falloff::Sharp:
        return std::pow(1 - x, 2);
    case Falloff::Constant:
        return 1;
    }
    return -1;
}

} // namespace

TEST_CASE("modeling: soft weights follow the falloff formula", "[modeling]")
{
    const HairMesh m = grid(6, 5, 3);
    const int32_t sel[] = {gridVertex(6, 5, 2, 2, 3), gridVertex(6, 5, 3, 2, 3)};
    const auto pos = m.positions();
    for (Falloff c :
         {Falloff::Smooth, Falloff::Blender, Falloff::Linear, Falloff::Sharp, Falloff::Constant}) {
        SoftSelection soft;
        soft.radius = 2.5;
        soft.curve = c;
        const auto w = softWeights(m, {sel, 2}, soft);
        std::size_t inside = 0;
        for (std::size_t v = 0; v < m.vertexCount(); ++v) {
            double d = std::numeric_limits<double>::infinity();
            for (int32_t s : sel)
                d = std::min(d, glm::distance(pos[v], pos[std::size_t(s)]));
            double want = d == 0 ? 1.0 : formula(c, d / 2.5);
            if (m.vertexLayers()[v] == 0 && d > 0) want = 0; // roots stay on the scalp
            CHECK(w[v] == Approx(want).margin(1e-14));
            inside += w[v] > 0;
        }
        CHECK(inside > 10);
    }
    CHECK(falloffWeight(Falloff::Smooth, 0.5, 1.0) == Approx(0.5625));
    CHECK(falloffWeight(Falloff::Blender, 0.5, 1.0) == Approx(0.5));
    CHECK_THROWS_AS(falloffWeight(Falloff::Smooth, 0.5, 0.0), Error);
}

TEST_CASE("modeling: a move re-solves the internal vertices as a direct relax does", "[modeling]")
{
    HairMesh m = grid(4, 4, 3);
    const int32_t tip = gridVertex(4, 4, 2, 2, 3);
    const int32_t sel[] = {tip};
    const Vec3 offset(0.4, -0.2, 0.7);

    HairMesh reference = m;
    reference.positions()[std::size_t(tip)] += offset;
    relaxInternal(reference);

    const HairMesh before = m;
    TransformResult r = moveVertices(m, {sel, 1}, offset);
    CHECK(r.moved == std::vector<int32_t>{tip});
    CHECK(r.solve.state.success);
    const auto cls = m.classifyVertices();
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const Vec3 d = m.positions()[v] - reference.positions()[v];
        CHECK(glm::length(d) < 1e-9);
        if (cls[v] != VertexClass::Internal && int32_t(v) != tip)
            CHECK(m.positions()[v] == before.positions()[v]);
    }
    CHECK(m.positions()[std::size_t(tip)] == before.positions()[std::size_t(tip)] + offset);
    CHECK(m.validate().empty());
}

TEST_CASE("modeling: rotate and scale with soft weights", "[modeling]")
{
    HairMesh m = grid(5, 5, 2);
    const int32_t sel[] = {gridVertex(5, 5, 2, 2, 2)};
    TransformOptions o;
    o.soft.radius = 2.0;
    o.relax = false;
    const auto w = softWeights(m, {sel, 1}, o.soft);
    const HairMesh before = m;
    const Vec3 pivot(2.5, 2.5, 0.0);
    const double angle = 0.7;
    rotateVertices(m, {sel, 1}, pivot, Vec3(0, 0, 2), angle, o);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const Vec3 p = before.positions()[v] - pivot;
        const double a = w[v] * angle;
        const Vec3 want = pivot + Vec3(std::cos(a) * p.x - std::sin(a) * p.y,
                                       std::sin(a) * p.x + std::cos(a) * p.y, p.z);
        CHECK(glm::distance(m.positions()[v], want) < 1e-12);
    }
    m = before;
    scaleVertices(m, {sel, 1}, pivot, Vec3(2.0, 0.5, 1.0), o);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const Vec3 p = before.positions()[v] - pivot;
        const Vec3 s = Vec3(1.0) + w[v] * (Vec3(2.0, 0.5, 1.0) - Vec3(1.0));
        CHECK(glm::distance(m.positions()[v], pivot + s * p) < 1e-12);
    }
}

TEST_CASE("modeling: mirror modeling is symmetric", "[modeling]")
{
    // Symmetric about x = 2: a 4 x 3 grid of 3 layers.
    HairMesh m = grid(4, 3, 3);
    Plane plane{Vec3(2, 0, 0), Vec3(1, 0, 0)};
    const int32_t sel[] = {gridVertex(4, 3, 0, 1, 3), gridVertex(4, 3, 1, 1, 2)};
    TransformOptions o;
    o.soft.radius = 1.6;
    o.mirror = plane;
    const Vec3 offset(-0.3, 0.25, 0.5);
    const HairMesh before = m;
    TransformResult r = moveVertices(m, {sel, 2}, offset, o);
    CHECK(r.solve.state.success);
    const auto image = mirrorVertices(before, plane, 1e-9);
    const auto cls = m.classifyVertices();
    std::size_t internal = 0, moved = 0;
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        REQUIRE(image[v] >= 0);
        Vec3 q = m.positions()[std::size_t(image[v])];
        q.x = 4.0 - q.x;
        const double err = glm::distance(m.positions()[v], q);
        if (cls[v] == VertexClass::Internal) {
            CHECK(err < 1e-6);
            ++internal;
        } else {
            CHECK(err <= 1e-12);
        }
        moved += m.positions()[v] != before.positions()[v];
    }
    CHECK(internal > 0);
    CHECK(moved > 8);
    // The selected side moved by the offset, its image by the mirrored offset.
    const int32_t a = gridVertex(4, 3, 0, 1, 3), b = gridVertex(4, 3, 4, 1, 3);
    CHECK(glm::distance(m.positions()[std::size_t(a)],
                        before.positions()[std::size_t(a)] + offset) < 1e-12);
    CHECK(glm::distance(m.positions()[std::size_t(b)],
                        before.positions()[std::size_t(b)] + Vec3(0.3, 0.25, 0.5)) < 1e-12);

    // A mesh that is not symmetric refuses, unchanged.
    HairMesh lopsided = grid(3, 3, 2);
    const HairMesh copy = lopsided;
    const int32_t s2[] = {gridVertex(3, 3, 0, 0, 2)};
    CHECK_THROWS_AS(moveVertices(lopsided, {s2, 1}, offset, o), Error);
    CHECK(lopsided == copy);
}

TEST_CASE("modeling: keep-out leaves no vertex inside a sphere", "[modeling]")
{
    HairMesh m = grid(6, 6, 4);
    const Vec3 c(3.0, 3.0, 1.6);
    const double radius = 1.5;
    KeepOutOptions ko;
    ko.sdf.distance = [&](const Vec3& p) { return glm::distance(p, c) - radius; };
    const auto insideCount = [&](const HairMesh& h, double tol) {
        std::size_t n = 0;
        for (std::size_t v = 0; v < h.vertexCount(); ++v)
            n += h.vertexLayers()[v] > 0 && ko.sdf.distance(h.positions()[v]) < -tol;
        return n;
    };
    REQUIRE(insideCount(m, 0.0) > 5);
    HairMesh a = m;
    const auto pushed = keepOut(a, ko);
    CHECK(!pushed.empty());
    CHECK(insideCount(a, ko.tolerance) == 0);
    CHECK(a.validate().empty());

    // The analytic gradient gives the same answer; as an option of a move, after the relax.
    ko.sdf.gradient = [&](const Vec3& p) { return glm::normalize(p - c); };
    HairMesh b = m;
    std::vector<int32_t> tips;
    for (int i = 0; i <= 6; ++i)
        for (int j = 0; j <= 6; ++j)
            tips.push_back(gridVertex(6, 6, i, j, 4));
    TransformOptions o;
    o.keepOut = ko;
    TransformResult r = moveVertices(b, {tips.data(), tips.size()}, Vec3(0, 0, -1.0), o);
    CHECK(!r.pushed.empty());
    CHECK(insideCount(b, ko.tolerance) == 0);

    // A distance that cannot be left (no gradient): refused, the mesh unchanged.
    KeepOutOptions stuck;
    stuck.sdf.distance = [](const Vec3&) { return -1.0; };
    HairMesh d = m;
    CHECK_THROWS_AS(keepOut(d, stuck), Error);
    CHECK(d == m);
}

TEST_CASE("modeling: extrude along a path follows the curve", "[modeling]")
{
    // A quarter circle in the xz plane from the centroid (1, 1, 0) of a 2 x 2 root grid, with
    // equal chords, taken as a polyline: layer k's centroid is path point k, and the frame
    // rotates in the plane only, so y offsets scale but do not turn.
    HairMesh m = grid(2, 2, 0);
    const int n = 8;
    const double R = 3.0;
    PathExtrudeOptions o;
    for (int k = 0; k <= n; ++k) {
        const double th = 0.5 * M_PI * k / n;
        o.path.push_back(Vec3(1 + R - R * std::cos(th), 1.0, R * std::sin(th)));
    }
    o.smooth = false;
    o.relax = false;
    o.scaleEnd = 0.5;
    o.taper = 2.0;
    const HairMesh root = m;
    std::vector<int32_t> faces = m.tipFaces();
    EditResult r = extrudeAlongPath(m, {faces.data(), faces.size()}, o);
    REQUIRE(m.validate().empty());
    CHECK(m.layerCount() == n + 1);
    CHECK(r.newVertices.size() == std::size_t(9 * n));
    const auto layers = m.vertexLayers();
    for (int k = 1; k <= n; ++k) {
        const double t = double(k) / n, s = 1 + (0.5 - 1) * t * t;
        Vec3 centroid(0.0);
        int count = 0;
        for (std::size_t v = 0; v < m.vertexCount(); ++v) {
            if (layers[v] != k) continue;
            centroid += m.positions()[v];
            ++count;
            const Vec3 base = root.positions()[std::size_t(m.rootVertex(int32_t(v)))];
            const Vec3 p = m.positions()[v];
            CHECK(p.y - 1.0 == Approx(s * (base.y - 1.0)).margin(1e-12));
            CHECK(glm::distance(p, o.path[std::size_t(k)]) ==
                  Approx(s * glm::distance(base, Vec3(1, 1, 0))).margin(1e-12));
        }
        REQUIRE(count == 9);
        CHECK(glm::distance(centroid / 9.0, o.path[std::size_t(k)]) < 1e-12);
    }
    // The frame carries the first tangent (the first chord) to the last (the last chord): the
    // offsets' components along them agree, scaled.
    const Vec3 t0 = glm::normalize(o.path[1] - o.path[0]);
    const Vec3 tn = glm::normalize(o.path[std::size_t(n)] - o.path[std::size_t(n - 1)]);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        if (layers[v] != n) continue;
        const Vec3 base = root.positions()[std::size_t(m.rootVertex(int32_t(v)))];
        CHECK(glm::dot(m.positions()[v] - o.path[std::size_t(n)], tn) ==
              Approx(0.5 * glm::dot(base - Vec3(1, 1, 0), t0)).margin(1e-12));
    }
}

TEST_CASE("modeling: path twist and the rotation-minimising frame", "[modeling]")
{
    // A straight path up z with a quarter turn: layer k is the root turned by twist * k / n.
    HairMesh m = grid(2, 2, 0);
    PathExtrudeOptions o;
    o.path = {Vec3(1, 1, 0), Vec3(1, 1, 4)};
    o.layers = 4;
    o.twist = 0.5 * M_PI;
    o.relax = false;
    const HairMesh root = m;
    auto faces = m.tipFaces();
    extrudeAlongPath(m, {faces.data(), faces.size()}, o);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const int k = m.vertexLayers()[v];
        const double a = o.twist * k / 4.0;
        const Vec3 b = root.positions()[std::size_t(m.rootVertex(int32_t(v)))] - Vec3(1, 1, 0);
        const Vec3 want(1 + std::cos(a) * b.x - std::sin(a) * b.y,
                        1 + std::sin(a) * b.x + std::cos(a) * b.y, k);
        CHECK(glm::distance(m.positions()[v], want) < 1e-12);
    }
    // With the relax the middle vertices are placed by the solver and the mesh stays valid.
    HairMesh relaxed = root;
    o.relax = true;
    o.smooth = true;
    o.path = {Vec3(1, 1, 0), Vec3(1, 2, 2), Vec3(2, 3, 3), Vec3(4, 3, 3)};
    o.layers = 12;
    extrudeAlongPath(relaxed, {faces.data(), faces.size()}, o);
    CHECK(relaxed.validate().empty());
    CHECK(relaxed.layerCount() == 13);

    // A planar curve keeps its plane's normal as the transported normal.
    std::vector<Vec3> arc;
    for (int i = 0; i <= 20; ++i)
        arc.push_back(Vec3(std::cos(0.2 * i), std::sin(0.2 * i), 0.0) * 2.0);
    CurveFrames f = rotationMinimisingFrames({arc.data(), arc.size()}, Vec3(0, 0, 1));
    for (const Vec3& nrm : f.normals)
        CHECK(glm::distance(nrm, Vec3(0, 0, 1)) < 1e-12);
    CHECK(f.arcLength.back() == Approx(20 * 2 * 2 * std::sin(0.1)));

    std::vector<int32_t> inner = {m.faceId(0, 1)};
    CHECK_THROWS_AS(extrudeAlongPath(m, {inner.data(), 1}, o), Error);
}

TEST_CASE("modeling: connected soft weights follow the edges", "[modeling]")
{
    // On the unit grid the shortest path along edges is the Manhattan distance.
    const HairMesh m = grid(5, 5, 3);
    const int32_t sel[] = {gridVertex(5, 5, 2, 2, 3)};
    SoftSelection soft;
    soft.radius = 2.5;
    soft.connected = true;
    soft.curve = Falloff::Linear;
    const auto w = softWeights(m, {sel, 1}, soft);
    const Vec3 c = m.positions()[std::size_t(sel[0])];
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const Vec3 d = glm::abs(m.positions()[v] - c);
        const double manhattan = d.x + d.y + d.z;
        const double want = m.vertexLayers()[v] == 0 && manhattan > 0 ? 0.0
                                                                      : formula(Falloff::Linear,
                                                                                manhattan / 2.5);
        CHECK(w[v] == Approx(want).margin(1e-14));
    }

    // Two locks 0.5 apart: the straight falloff reaches across the gap, the connected one not.
    fixtures::GridPolygons a = fixtures::gridPolygons(1, 1, [](int i, int j) {
        return Vec3(i, j, 0);
    });
    std::vector<Vec3> pos = a.positions;
    std::vector<int32_t> sizes = {4, 4}, corners = a.corners;
    for (int32_t k = 0; k < 4; ++k) {
        pos.push_back(a.positions[std::size_t(k)] + Vec3(1.5, 0, 0));
        corners.push_back(a.corners[std::size_t(k)] + 4);
    }
    HairMesh two = HairMesh::fromPolygons(pos, sizes, corners);
    fixtures::extrudeTranslated(two, 1, Vec3(0, 0, 1));
    SelectQuery q;
    q.layers = std::vector<int32_t>{1};
    q.box = SelectBox{Vec3(0.9, -1, -1), Vec3(1.1, 5, 5)};
    const auto edge = selectVertices(two, q);  // the first lock's top edge at x = 1
    REQUIRE(edge.size() == 2);
    SoftSelection s2;
    s2.radius = 1.0;
    const auto straight = softWeights(two, {edge.data(), edge.size()}, s2);
    s2.connected = true;
    const auto along = softWeights(two, {edge.data(), edge.size()}, s2);
    for (std::size_t v = 0; v < two.vertexCount(); ++v) {
        const double x = two.positions()[v].x;  // the second lock's near edge
        if (x < 1.2 || x > 1.8 || two.vertexLayers()[v] == 0) continue;
        CHECK(straight[v] > 0);  // 0.5 across the gap
        CHECK(along[v] == 0);
    }
}

TEST_CASE("modeling: a path into a sphere with keep-out ends outside it", "[modeling]")
{
    HairMesh m = grid(2, 2, 0);
    PathExtrudeOptions o;
    o.path = {Vec3(1, 1, 0), Vec3(1, 1, 2), Vec3(1, 1, 4), Vec3(1, 1, 6)};
    o.smooth = false;
    const Vec3 c(1.3, 1.0, 3.0);
    KeepOutOptions ko;
    ko.sdf.distance = [&](const Vec3& p) { return glm::distance(p, c) - 1.2; };
    o.keepOut = ko;
    auto faces = m.tipFaces();
    extrudeAlongPath(m, {faces.data(), faces.size()}, o);
    CHECK(m.validate().empty());
    CHECK(m.layerCount() == 4);
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (m.vertexLayers()[v] > 0) CHECK(ko.sdf.distance(m.positions()[v]) >= -ko.tolerance);
    // Without it some vertex is inside (the path runs through the sphere).
    HairMesh plain = grid(2, 2, 0);
    o.keepOut.reset();
    extrudeAlongPath(plain, {faces.data(), faces.size()}, o);
    std::size_t inside = 0;
    for (std::size_t v = 0; v < plain.vertexCount(); ++v)
        inside += ko.sdf.distance(plain.positions()[v]) < 0;
    CHECK(inside > 0);
}
