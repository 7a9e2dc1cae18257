// SPDX-License-Identifier: Apache-2.0
// Plugin SDK: the small vector maths every exporter rewrites (bounds, cameras, frames), on
// doubles, header-only. Part of hairmesh::plugin_sdk (docs/plugins.md).
#ifndef HAIRMESH_SDK_VEC3_HPP
#define HAIRMESH_SDK_VEC3_HPP

#include <algorithm>
#include <cmath>

namespace hairmesh {
namespace sdk {

struct Vec3 {
    double x, y, z;
};

inline Vec3 operator+(Vec3 a, Vec3 b)
{
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(Vec3 a, Vec3 b)
{
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(Vec3 a, double s)
{
    return {a.x * s, a.y * s, a.z * s};
}
inline double dot(Vec3 a, Vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a)
{
    return std::sqrt(dot(a, a));
}
// a scaled to unit length; a zero vector is returned as it is.
inline Vec3 normalize(Vec3 a)
{
    double l = length(a);
    return l > 0 ? a * (1.0 / l) : a;
}
// Component-wise minimum and maximum (std::min / std::max per component, a first).
inline Vec3 min(Vec3 a, Vec3 b)
{
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 max(Vec3 a, Vec3 b)
{
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool isFinite(Vec3 a)
{
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// An axis-aligned box grown point by point; empty() until the first point.
struct Bounds {
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    Vec3 hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    void grow(Vec3 p)
    {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    bool empty() const { return !(lo.x <= hi.x); }
};

} // namespace sdk
} // namespace hairmesh

#endif // HAIRMESH_SDK_VEC3_HPP
