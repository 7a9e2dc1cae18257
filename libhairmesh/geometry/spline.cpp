// SPDX-License-Identifier: Apache-2.0
#include <hairmesh/geometry.hpp>

#include <glm/geometric.hpp>

#include <cmath>

namespace hairmesh {

double splineAlpha(SplineType type)
{
    switch (type) {
    case SplineType::Uniform: return 0.0;
    case SplineType::Chordal: return 1.0;
    case SplineType::Centripetal:
    default: return 0.5;
    }
}

// Knot spacing |d|^alpha, kept positive so coincident points do not divide by zero.
static double knotStep(const Vec3& a, const Vec3& b, double alpha)
{
    double d = glm::length(b - a);
    double s = alpha == 0.0 ? 1.0 : std::pow(d, alpha);
    return s > 1e-12 ? s : 1e-12;
}

void CatmullRom::build(const Vec3* pts, std::size_t n, SplineType type)
{
    const double alpha = splineAlpha(type);
    points.assign(pts, pts + n);
    knots.assign(n, 0.0);
    tangents.assign(n, Vec3(0.0));
    if (n < 2) return;
    for (std::size_t i = 1; i < n; ++i)
        knots[i] = knots[i - 1] + knotStep(pts[i - 1], pts[i], alpha);
    // Ends: mirrored phantom points make the end tangent the end chord.
    tangents[0] = (pts[1] - pts[0]) / (knots[1] - knots[0]);
    tangents[n - 1] = (pts[n - 1] - pts[n - 2]) / (knots[n - 1] - knots[n - 2]);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        // Derivative at t_i of the Barry-Goldman pyramid over P_{i-1}, P_i, P_{i+1}: both
        // segments meeting at P_i share it, which makes the spline C1 in t.
        double t0 = knots[i - 1], t1 = knots[i], t2 = knots[i + 1];
        tangents[i] = (pts[i] - pts[i - 1]) / (t1 - t0) - (pts[i + 1] - pts[i - 1]) / (t2 - t0) +
                      (pts[i + 1] - pts[i]) / (t2 - t1);
    }
}

Vec3 CatmullRom::evaluate(std::size_t s, double u, Vec3* derivative) const
{
    if (points.size() < 2) {
        if (derivative) *derivative = Vec3(0.0);
        return points.empty() ? Vec3(0.0) : points[0];
    }
    const double h = knots[s + 1] - knots[s];
    const Vec3 &p0 = points[s], &p1 = points[s + 1];
    const Vec3 m0 = tangents[s] * h, m1 = tangents[s + 1] * h;
    const double u2 = u * u, u3 = u2 * u;
    if (derivative) {
        *derivative = (6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 +
                      (3 * u2 - 2 * u) * m1;
    }
    return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 +
           (u3 - u2) * m1;
}

} // namespace hairmesh
