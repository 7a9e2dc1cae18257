// SPDX-License-Identifier: Apache-2.0
#include <hairmesh/geometry.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <vector>

namespace hairmesh {

void meanValueCoordinates(double* w, const Vec2* v, std::size_t n, const Vec2& x)
{
    if (n == 0) return;
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) scale = std::fmax(scale, glm::length(v[i] - x));
    const double vertexEps = 1e-14 * (scale > 0.0 ? scale : 1.0);

    // Small polygons stay on the stack; n-gons of any size work.
    double sBuf[3 * 16];
    std::vector<double> heap;
    double* buf = sBuf;
    if (n > 16) { heap.resize(3 * n); buf = heap.data(); }
    double* r = buf;

    for (std::size_t i = 0; i < n; ++i) {
        r[i] = glm::length(v[i] - x);
        if (r[i] <= vertexEps) {  // Lagrange property at a corner
            for (std::size_t j = 0; j < n; ++j) w[j] = j == i ? 1.0 : 0.0;
            return;
        }
    }
    double* tanHalf = buf + n;  // tan(alpha_i / 2), signed angle at x over edge (i, i+1)
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t j = (i + 1) % n;
        Vec2 si = v[i] - x, sj = v[j] - x;
        double A = si.x * sj.y - si.y * sj.x;  // r_i r_j sin(alpha)
        double D = si.x * sj.x + si.y * sj.y;  // r_i r_j cos(alpha)
        double rr = r[i] * r[j];
        if (std::fabs(A) <= 1e-13 * rr && D < 0.0) {  // x on edge (i, j): linear weights
            for (std::size_t k = 0; k < n; ++k) w[k] = 0.0;
            w[i] = r[j] / (r[i] + r[j]);
            w[j] = r[i] / (r[i] + r[j]);
            return;
        }
        tanHalf[i] = A / (rr + D);  // sin / (1 + cos), stable away from alpha = pi
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t p = (i + n - 1) % n;
        w[i] = (tanHalf[p] + tanHalf[i]) / r[i];
        sum += w[i];
    }
    if (sum != 0.0 && std::isfinite(sum)) {
        for (std::size_t i = 0; i < n; ++i) w[i] /= sum;
    } else {
        for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / double(n);
    }
}

void meanValueCoordinates3(double* w, const Vec3* c, std::size_t n, const Vec3& x)
{
    PolygonPlane plane = polygonPlane(c, n);
    Vec2 sBuf[16];
    std::vector<Vec2> heap;
    Vec2* p = sBuf;
    if (n > 16) { heap.resize(n); p = heap.data(); }
    for (std::size_t i = 0; i < n; ++i) p[i] = plane.project(c[i]);
    meanValueCoordinates(w, p, n, plane.project(x));
}

} // namespace hairmesh
