// SPDX-License-Identifier: Apache-2.0
// geometry.hpp: polygons, mean value coordinates, Catmull-Rom.
#include <catch2/catch.hpp>

#include <hairmesh/geometry.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace hairmesh;

namespace {

std::vector<Vec2> regular(int n, double r = 1.0)
{
    std::vector<Vec2> p;
    for (int i = 0; i < n; ++i)
        p.push_back({r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n)});
    return p;
}

// A concave "L": six corners, counter-clockwise.
std::vector<Vec2> lShape() { return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}; }

bool insidePolygon(const std::vector<Vec2>& p, Vec2 x)
{
    bool in = false;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        if ((p[i].y > x.y) != (p[j].y > x.y) &&
            x.x < (p[j].x - p[i].x) * (x.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
            in = !in;
    return in;
}

void checkMvcProperties(const std::vector<Vec2>& poly, Vec2 x, bool convex)
{
    std::vector<double> w(poly.size());
    meanValueCoordinates(w.data(), poly.data(), poly.size(), x);
    double sum = 0.0;
    Vec2 rec(0.0);
    for (std::size_t i = 0; i < poly.size(); ++i) {
        sum += w[i];
        rec += w[i] * poly[i];
        if (convex) CHECK(w[i] > 0.0);
    }
    CHECK(sum == Approx(1.0).margin(1e-12));           // partition of unity
    CHECK(rec.x == Approx(x.x).margin(1e-12));         // linear precision
    CHECK(rec.y == Approx(x.y).margin(1e-12));
}

} // namespace

TEST_CASE("MVC: partition of unity, linear precision and positivity in convex polygons", "[mvc]")
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int n : {3, 4, 5, 8, 17, 40}) {
        auto poly = regular(n);
        for (int t = 0; t < 200; ++t) {
            Vec2 x(U(rng), U(rng));
            if (!insidePolygon(poly, x)) continue;
            checkMvcProperties(poly, x, true);
        }
    }
}

TEST_CASE("MVC: concave polygon keeps partition of unity and linear precision", "[mvc]")
{
    auto poly = lShape();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(0.0, 2.0);
    int tested = 0;
    for (int t = 0; t < 500; ++t) {
        Vec2 x(U(rng), U(rng));
        if (!insidePolygon(poly, x)) continue;
        checkMvcProperties(poly, x, false);
        ++tested;
    }
    CHECK(tested > 100);
    // Clockwise orientation gives the same weights.
    std::vector<Vec2> cw(poly.rbegin(), poly.rend());
    std::vector<double> a(6), b(6);
    Vec2 x(0.5, 1.5);
    meanValueCoordinates(a.data(), poly.data(), 6, x);
    meanValueCoordinates(b.data(), cw.data(), 6, x);
    for (int i = 0; i < 6; ++i) CHECK(a[i] == Approx(b[5 - i]).margin(1e-14));
}

TEST_CASE("MVC: Lagrange property at corners and linear weights on edges", "[mvc]")
{
    auto poly = lShape();
    std::vector<double> w(poly.size());
    for (std::size_t i = 0; i < poly.size(); ++i) {
        meanValueCoordinates(w.data(), poly.data(), poly.size(), poly[i]);
        for (std::size_t j = 0; j < poly.size(); ++j) CHECK(w[j] == (i == j ? 1.0 : 0.0));
    }
    // A point at 30% along edge (1, 2): weights 0.7 and 0.3 exactly, others 0.
    Vec2 x = poly[1] + 0.25 * (poly[2] - poly[1]);
    meanValueCoordinates(w.data(), poly.data(), poly.size(), x);
    CHECK(w[1] == Approx(0.75).margin(1e-15));
    CHECK(w[2] == Approx(0.25).margin(1e-15));
    for (int j : {0, 3, 4, 5}) CHECK(w[j] == 0.0);
}

TEST_CASE("MVC: hand-computed case in the unit square", "[mvc]")
{
    // At the centre of a square all weights are 1/4 by symmetry. At (1/4, 1/2), by hand:
    // r0 = r3 = sqrt(1/16 + 1/4) = sqrt(5)/4, r1 = r2 = sqrt(9/16 + 1/4) = sqrt(13)/4;
    // tan(a/2) over edge 0-1 (and 2-3) from the angle subtended, over edge 1-2 and 3-0 likewise.
    std::vector<Vec2> sq = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::vector<double> w(4);
    meanValueCoordinates(w.data(), sq.data(), 4, Vec2(0.5, 0.5));
    for (double v : w) CHECK(v == Approx(0.25).margin(1e-15));

    Vec2 x(0.25, 0.5);
    auto angle = [&](Vec2 a, Vec2 b) {
        Vec2 u = a - x, v = b - x;
        return std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y);
    };
    double t[4];
    for (int i = 0; i < 4; ++i) t[i] = std::tan(angle(sq[i], sq[(i + 1) % 4]) / 2);
    double raw[4], sum = 0;
    for (int i = 0; i < 4; ++i) {
        raw[i] = (t[(i + 3) % 4] + t[i]) / glm::length(sq[i] - x);
        sum += raw[i];
    }
    meanValueCoordinates(w.data(), sq.data(), 4, x);
    for (int i = 0; i < 4; ++i) CHECK(w[i] == Approx(raw[i] / sum).margin(1e-14));
    // And the closed form: the left corners weigh more, symmetric top/bottom.
    CHECK(w[0] == Approx(w[3]).margin(1e-15));
    CHECK(w[1] == Approx(w[2]).margin(1e-15));
    CHECK(w[0] > w[1]);
    // Hand values: tan(a/2) = sin a / (1 + cos a). Edge 0-1: vectors (-1/4,-1/2), (3/4,-1/2):
    // cross = 1/8 + 3/8 = 1/2, dot = -3/16 + 1/4 = 1/16, |u||v| = sqrt(5)/4 * sqrt(13)/4.
    double rr = std::sqrt(5.0) * std::sqrt(13.0) / 16.0;
    double t01 = 0.5 / (rr + 1.0 / 16.0);
    // Edge 1-2: (3/4,-1/2), (3/4,1/2): cross = 3/8 + 3/8 = 3/4, dot = 9/16 - 1/4 = 5/16.
    double t12 = 0.75 / (13.0 / 16.0 + 5.0 / 16.0);
    // Edge 3-0: (-1/4,1/2), (-1/4,-1/2): cross = 1/8 + 1/8 = 1/4, dot = 1/16 - 1/4 = -3/16.
    double t30 = 0.25 / (5.0 / 16.0 - 3.0 / 16.0);
    double w0 = (t30 + t01) / (std::sqrt(5.0) / 4), w1 = (t01 + t12) / (std::sqrt(13.0) / 4);
    CHECK(w[0] == Approx(w0 / (2 * w0 + 2 * w1)).margin(1e-14));
}

TEST_CASE("MVC in 3D: non-planar faces use the best-fit plane", "[mvc]")
{
    // A planar quad tilted in 3D: linear precision holds in 3D.
    Vec3 c[4] = {{0, 0, 0}, {2, 0, 1}, {2, 2, 1}, {0, 2, 0}};
    Vec3 x = 0.3 * c[0] + 0.2 * c[1] + 0.4 * c[2] + 0.1 * c[3];
    double w[4];
    meanValueCoordinates3(w, c, 4, x);
    Vec3 r(0.0);
    for (int i = 0; i < 4; ++i) r += w[i] * c[i];
    CHECK(glm::length(r - x) < 1e-12);
    // A non-planar quad: weights still sum to one, are positive, reproduce corners exactly.
    Vec3 q[4] = {{0, 0, 0}, {1, 0, 0.3}, {1, 1, 0}, {0, 1, 0.3}};
    meanValueCoordinates3(w, q, 4, Vec3(0.5, 0.5, 0.15));
    CHECK(w[0] + w[1] + w[2] + w[3] == Approx(1.0).margin(1e-14));
    for (double v : w) CHECK(v == Approx(0.25).margin(1e-12));
    meanValueCoordinates3(w, q, 4, q[2]);
    CHECK(w[2] == 1.0);
}

TEST_CASE("polygon: area, plane and ear clipping of a concave polygon", "[polygon]")
{
    auto L = lShape();
    std::vector<int32_t> tris;
    triangulatePolygon(tris, L.data(), L.size());
    REQUIRE(tris.size() == 12);
    double area = 0.0;
    for (std::size_t k = 0; k < tris.size(); k += 3) {
        Vec2 a = L[tris[k]], b = L[tris[k + 1]], c = L[tris[k + 2]];
        double s = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        CHECK(s > 0.0);  // every ear keeps the polygon's orientation: none is outside
        area += s;
    }
    CHECK(area == Approx(3.0).margin(1e-12));
    std::vector<Vec3> L3;
    for (auto p : L) L3.push_back(Vec3(p.x, 5.0, p.y));
    CHECK(polygonArea(L3.data(), L3.size()) == Approx(3.0).margin(1e-12));
    PolygonPlane pl = polygonPlane(L3.data(), L3.size());
    CHECK(std::fabs(pl.normal.y) == Approx(1.0).margin(1e-12));
    CHECK(glm::dot(pl.u, pl.v) == Approx(0.0).margin(1e-14));
}

TEST_CASE("Catmull-Rom: interpolates its points and is C1 at them", "[spline]")
{
    std::vector<Vec3> pts = {{0, 0, 0}, {1, 2, 0},    {1.5, 2.2, 1},
                             {4, 0, 1}, {4.1, -3, 2}, {4.1, -3.05, 2.01}};
    for (SplineType type : {SplineType::Centripetal, SplineType::Uniform, SplineType::Chordal}) {
        CatmullRom cr;
        cr.build(pts.data(), pts.size(), type);
        for (std::size_t s = 0; s + 1 < pts.size(); ++s) {
            CHECK(glm::length(cr.evaluate(s, 0.0) - pts[s]) < 1e-12);
            CHECK(glm::length(cr.evaluate(s, 1.0) - pts[s + 1]) < 1e-12);
            // The derivative is the derivative: central differences agree.
            for (double u : {0.2, 0.5, 0.9}) {
                Vec3 d;
                cr.evaluate(s, u, &d);
                double h = 1e-6;
                Vec3 fd = (cr.evaluate(s, u + h) - cr.evaluate(s, u - h)) / (2 * h);
                CHECK(glm::length(d - fd) < 1e-5 * (1 + glm::length(d)));
            }
        }
        // C1 in the knot parameter t: d/dt from the left equals d/dt from the right.
        for (std::size_t s = 0; s + 2 < pts.size(); ++s) {
            Vec3 dl, dr;
            cr.evaluate(s, 1.0, &dl);
            cr.evaluate(s + 1, 0.0, &dr);
            double hl = cr.knots[s + 1] - cr.knots[s], hr = cr.knots[s + 2] - cr.knots[s + 1];
            CHECK(glm::length(dl / hl - dr / hr) < 1e-9 * (1 + glm::length(dl / hl)));
        }
    }
    // Uniform knots on equally spaced colinear points reproduce the line exactly.
    std::vector<Vec3> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    CatmullRom cr;
    cr.build(line.data(), line.size(), SplineType::Uniform);
    CHECK(glm::length(cr.evaluate(1, 0.3) - Vec3(1.3)) < 1e-12);
    CHECK(splineAlpha(SplineType::Centripetal) == 0.5);
}
