// SPDX-License-Identifier: Apache-2.0
#include <hairmesh/geometry.hpp>

#include <glm/geometric.hpp>

#include <cmath>

namespace hairmesh {

static Vec3 newell(const Vec3* c, std::size_t n)
{
    Vec3 N(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& a = c[i];
        const Vec3& b = c[(i + 1) % n];
        N.x += (a.y - b.y) * (a.z + b.z);
        N.y += (a.z - b.z) * (a.x + b.x);
        N.z += (a.x - b.x) * (a.y + b.y);
    }
    return N;
}

PolygonPlane polygonPlane(const Vec3* c, std::size_t n)
{
    PolygonPlane p;
    if (n == 0) return p;
    for (std::size_t i = 0; i < n; ++i) p.origin += c[i];
    p.origin /= double(n);
    Vec3 N = newell(c, n);
    double len = glm::length(N);
    if (!(len > 0.0) || !std::isfinite(len)) return p;
    p.normal = N / len;
    // u along the longest-ish direction orthogonal to the normal, for a well-conditioned basis.
    Vec3 a = std::fabs(p.normal.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    p.u = glm::normalize(glm::cross(a, p.normal));
    p.v = glm::cross(p.normal, p.u);
    return p;
}

double polygonArea(const Vec3* c, std::size_t n)
{
    return 0.5 * glm::length(newell(c, n));
}

static double cross2(const Vec2& a, const Vec2& b, const Vec2& c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

void triangulatePolygon(std::vector<int32_t>& tris, const Vec2* c, std::size_t n)
{
    tris.clear();
    if (n < 3) return;
    double area2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = c[i];
        const Vec2& b = c[(i + 1) % n];
        area2 += a.x * b.y - b.x * a.y;
    }
    const double orient = area2 >= 0.0 ? 1.0 : -1.0;
    std::vector<int32_t> idx(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = int32_t(i);
    std::size_t guard = 0;
    while (idx.size() > 3 && guard < n * n) {
        ++guard;
        bool clipped = false;
        const std::size_t m = idx.size();
        for (std::size_t i = 0; i < m; ++i) {
            int32_t ia = idx[(i + m - 1) % m], ib = idx[i], ic = idx[(i + 1) % m];
            if (orient * cross2(c[ia], c[ib], c[ic]) <= 0.0) continue;  // reflex or flat
            bool inside = false;
            for (std::size_t j = 0; j < m && !inside; ++j) {
                int32_t id = idx[j];
                if (id == ia || id == ib || id == ic) continue;
                const Vec2& p = c[id];
                double d1 = orient * cross2(c[ia], c[ib], p);
                double d2 = orient * cross2(c[ib], c[ic], p);
                double d3 = orient * cross2(c[ic], c[ia], p);
                inside = d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0;
            }
            if (inside) continue;
            tris.insert(tris.end(), {ia, ib, ic});
            idx.erase(idx.begin() + std::ptrdiff_t(i));
            clipped = true;
            break;
        }
        if (!clipped) break;
    }
    if (idx.size() == 3) {
        tris.insert(tris.end(), {idx[0], idx[1], idx[2]});
    } else {
        // Not simple (or all remaining ears are flat): fan over what is left.
        for (std::size_t i = 1; i + 1 < idx.size(); ++i)
            tris.insert(tris.end(), {idx[0], idx[i], idx[i + 1]});
    }
}

} // namespace hairmesh
