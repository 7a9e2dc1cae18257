// SPDX-License-Identifier: Apache-2.0
// scalp.hpp: mixed winding fixed (every shared root edge walked both ways afterwards, checked
// edge by edge here), outward normals on a dome, and the units of defaults and sizes.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/scalp.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <map>

using namespace hairmesh;

namespace {

// A dome z = 2 - 0.05 (x^2 + y^2) over a centred n x n grid, faces counter-clockwise about +z
// (outward) except those in `reversed`.
HairMesh dome(int n, const std::vector<int32_t>& reversed, double scale = 1.0)
{
    fixtures::GridPolygons g = fixtures::gridPolygons(n, n, [&](int i, int j) {
        const double x = i - 0.5 * n, y = j - 0.5 * n;
        return scale * Vec3(x, y, 2.0 - 0.05 * (x * x + y * y));
    });
    for (int32_t f : reversed)
        std::reverse(g.corners.begin() + 4 * f, g.corners.begin() + 4 * f + 4);
    return g.mesh();
}

// Directed root edges seen twice (two faces walking one edge the same way).
std::size_t disagreements(const HairMesh& m)
{
    std::map<std::pair<int32_t, int32_t>, int> directed;
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        const auto f = m.bundleFace(int32_t(b), 0);
        for (std::size_t i = 0; i < f.size(); ++i)
            ++directed[{f[i], f[(i + 1) % f.size()]}];
    }
    std::size_t n = 0;
    for (const auto& e : directed)
        n += e.second > 1;
    return n;
}

// Sum over root faces of Newell's normal . (centroid - c): > 0 when they face away from c.
double flux(const HairMesh& m, const Vec3& c)
{
    double s = 0;
    for (std::size_t b = 0; b < m.bundleCount(); ++b) {
        const auto f = m.bundleFace(int32_t(b), 0);
        Vec3 nw(0.0), cen(0.0);
        for (std::size_t i = 0; i < f.size(); ++i) {
            nw += glm::cross(m.positions()[std::size_t(f[i])],
                             m.positions()[std::size_t(f[(i + 1) % f.size()])]);
            cen += m.positions()[std::size_t(f[i])];
        }
        s += glm::dot(nw, cen / double(f.size()) - c);
    }
    return s;
}

} // namespace

TEST_CASE("scalp: mixed winding is fixed from adjacency", "[scalp]")
{
    HairMesh m = dome(6, {3, 8, 9, 20});
    REQUIRE(disagreements(m) > 0);
    const HairMesh before = m;
    OrientReport check = checkScalpOrientation(m);
    CHECK(check.flippedWinding == std::vector<int32_t>{3, 8, 9, 20});
    CHECK(m == before);
    OrientReport r = orientScalp(m);
    CHECK(r.flippedWinding == std::vector<int32_t>{3, 8, 9, 20});
    CHECK(r.flippedOutward.empty());
    CHECK(r.components == 1);
    CHECK(r.orientable);
    CHECK(!r.warnings.empty());
    CHECK(disagreements(m) == 0);
    CHECK(m.validate().empty());
    CHECK(m.positions().size() == before.positions().size());
    CHECK(flux(m, Vec3(0, 0, 0)) > 0);
    // A second pass finds nothing to do.
    CHECK(orientScalp(m).flippedWinding.empty());
}

TEST_CASE("scalp: normals turned outward, or kept with a warning", "[scalp]")
{
    std::vector<int32_t> all(36);
    for (int i = 0; i < 36; ++i)
        all[std::size_t(i)] = i;
    // Every face reversed, and a few turned back: the majority (inward) wins the winding pass,
    // then the outward pass flips the whole dome.
    std::vector<int32_t> most(all.begin(), all.end() - 3);
    HairMesh m = dome(6, most);
    fixtures::extrudeTranslated(m, 2, Vec3(0, 0, 0.5));
    REQUIRE(m.validate().empty());
    HairMesh kept = m;
    OrientOptions keep;
    keep.mode = OrientMode::Keep;
    OrientReport rk = orientScalp(kept, keep);
    CHECK(rk.flippedWinding.size() == 3);
    CHECK(rk.inwardComponents == 1);
    CHECK(flux(kept, Vec3(0)) < 0);

    OrientReport r = orientScalp(m);
    CHECK(r.flippedWinding.size() == 3);
    CHECK(r.flippedOutward.size() == 36);
    CHECK(r.inwardComponents == 0);
    CHECK(flux(m, Vec3(0)) > 0);
    CHECK(disagreements(m) == 0);
    // The layers above follow their root faces: still a valid hair mesh, same positions.
    CHECK(m.validate().empty());
    CHECK(m.layerCount() == 3);

    // A given inside point above the dome reverses the verdict.
    OrientOptions above;
    above.inside = Vec3(0, 0, 50);
    above.mode = OrientMode::Keep;
    CHECK(checkScalpOrientation(m, above).inwardComponents == 1);
    // A flat scalp cannot be judged.
    HairMesh flat = fixtures::gridMesh(3, 3, [](int i, int j) { return Vec3(i, j, 0); });
    CHECK(checkScalpOrientation(flat).flatComponents == 1);
}

TEST_CASE("scalp: defaults follow the units, sizes are checked against them", "[scalp]")
{
    CHECK(defaultLength(Units::Centimetres, 1.5) == 1.5);
    CHECK(defaultLength(Units::None, 1.5) == 1.5);
    CHECK(defaultLength(Units::Millimetres, 1.5) == Approx(15.0));
    CHECK(defaultLength(Units::Metres, 1.5) == Approx(0.015));
    CHECK(defaultLength(Units::Inches, 2.54) == Approx(1.0));
    for (Units u : {Units::Millimetres, Units::Centimetres, Units::Metres, Units::Inches})
        CHECK(defaultLength(u, 100.0) * metresPerUnit(u) == Approx(1.0));

    // A 6 x 6 dome spans about 8.5 units: fine in cm, wrong in m and mm.
    HairMesh m = dome(6, {}, 3.0);      // about 25 units across
    CHECK(scalpSizeWarning(m).empty()); // units None: not checked
    m.setUnits(Units::Centimetres);
    CHECK(scalpSizeCentimetres(m) == Approx(25.5).epsilon(0.05));
    CHECK(scalpSizeWarning(m).empty());
    m.setUnits(Units::Metres);
    const std::string w = scalpSizeWarning(m);
    CHECK(w.find("cm?") != std::string::npos);
    m.setUnits(Units::Millimetres);
    CHECK(scalpSizeWarning(m).find("cm?") != std::string::npos);
}
