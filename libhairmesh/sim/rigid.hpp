// SPDX-License-Identifier: Apache-2.0
// The rigid-body pieces of the XPBD solver (Mueller et al. 2020): unit quaternions, thin-rod
// inertia and the two constraint projections (a positional one between two body points, an
// angular one between two orientations), written once and used by every constraint kind.
#pragma once

#include <hairmesh/common.hpp>

#include <glm/geometric.hpp>

#include <cmath>

namespace hairmesh {
namespace internal {

struct Quat {
    double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

inline Quat mul(const Quat& a, const Quat& b)
{
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline Quat normalized(const Quat& q)
{
    double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    double s = n > 0.0 ? 1.0 / n : 1.0;
    return {q.w * s, q.x * s, q.y * s, q.z * s};
}
inline Vec3 rotate(const Quat& q, const Vec3& v)
{
    // v + 2 u x (u x v + w v), u = (x, y, z)
    Vec3 u(q.x, q.y, q.z);
    Vec3 t = 2.0 * glm::cross(u, v);
    return v + q.w * t + glm::cross(u, t);
}
// The link axis: the body's local +z in world space.
inline Vec3 axisOf(const Quat& q)
{
    return {2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
            1.0 - 2.0 * (q.x * q.x + q.y * q.y)};
}
// q advanced by the small world-space rotation vector r: q + 0.5 [r, 0] q, normalised.
inline Quat addRotation(const Quat& q, const Vec3& r)
{
    Quat d = mul(Quat{0.0, r.x, r.y, r.z}, q);
    return normalized({q.w + 0.5 * d.w, q.x + 0.5 * d.x, q.y + 0.5 * d.y, q.z + 0.5 * d.z});
}
// The rotation vector 2 vec(q) of q taken on the hemisphere w >= 0 (the XPBD angle measure).
inline Vec3 rotationVector(const Quat& q)
{
    double s = q.w < 0.0 ? -2.0 : 2.0;
    return {s * q.x, s * q.y, s * q.z};
}
// The quaternion whose rotationVector is r (|r| < 2).
inline Quat fromRotationVector(const Vec3& r)
{
    Vec3 h = 0.5 * r;
    double s = glm::dot(h, h);
    return {std::sqrt(std::max(0.0, 1.0 - s)), h.x, h.y, h.z};
}
// The shortest rotation taking +z to the unit vector d.
inline Quat fromZTo(const Vec3& d)
{
    if (d.z < -1.0 + 1e-12) return {0.0, 1.0, 0.0, 0.0};
    Quat q{1.0 + d.z, -d.y, d.x, 0.0};  // (1 + e_z . d, e_z x d)
    return normalized(q);
}
inline Quat slerp(const Quat& a, Quat b, double t)
{
    double c = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    if (c < 0.0) { b = {-b.w, -b.x, -b.y, -b.z}; c = -c; }
    double wa = 1.0 - t, wb = t;
    if (c < 0.9995) {
        double th = std::acos(c), s = std::sin(th);
        wa = std::sin((1.0 - t) * th) / s;
        wb = std::sin(t * th) / s;
    }
    return normalized({wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y,
                       wa * a.z + wb * b.z});
}

// A link: a thin uniform rod along its local z, centred on x, of half length h.
struct Body {
    Vec3 x{0.0}, xPrev{0.0}, v{0.0}, omega{0.0};
    Quat q, qPrev;
    double invMass = 0.0;
    double invIPerp = 0.0, invIAxis = 0.0;  // inverse inertia across and along the rod
    double halfLength = 0.0;
};

// Inverse world inertia of an axisymmetric rod with axis a applied to u.
inline Vec3 applyInvInertia(const Body& b, const Vec3& a, const Vec3& u)
{
    return b.invIPerp * u + (b.invIAxis - b.invIPerp) * glm::dot(a, u) * a;
}

// Positional XPBD projection (Mueller et al. 2020, eq. 2-9) moving the point of body 1 at
// world offset r1 (from its centre) by +correction and that of body 2 (may be null: static) by
// -correction along n, |correction| chosen for the violation c >= 0 and compliance alphaT
// (alpha / h^2). Returns the multiplier delta lambda. a1, a2: the bodies' axes.
inline double projectPoints(Body& b1, const Vec3& a1, const Vec3& r1, Body* b2, const Vec3& a2,
                            const Vec3& r2, const Vec3& n, double c, double alphaT)
{
    Vec3 rn1 = glm::cross(r1, n);
    double w = b1.invMass + glm::dot(rn1, applyInvInertia(b1, a1, rn1));
    Vec3 rn2(0.0);
    if (b2) {
        rn2 = glm::cross(r2, n);
        w += b2->invMass + glm::dot(rn2, applyInvInertia(*b2, a2, rn2));
    }
    if (w + alphaT <= 0.0) return 0.0;
    double dl = c / (w + alphaT);
    b1.x += (dl * b1.invMass) * n;
    b1.q = addRotation(b1.q, dl * applyInvInertia(b1, a1, rn1));
    if (b2) {
        b2->x -= (dl * b2->invMass) * n;
        b2->q = addRotation(b2->q, -dl * applyInvInertia(*b2, a2, rn2));
    }
    return dl;
}

// Angular XPBD projection rotating body 1 by a part of the rotation vector phi and body 2 (may
// be null) by the opposite, with compliance alphaT.
inline void projectAngle(Body& b1, const Vec3& a1, Body* b2, const Vec3& a2, const Vec3& phi,
                         double alphaT)
{
    double th = std::sqrt(glm::dot(phi, phi));
    if (th < 1e-15) return;
    Vec3 n = phi / th;
    double w = glm::dot(n, applyInvInertia(b1, a1, n));
    if (b2) w += glm::dot(n, applyInvInertia(*b2, a2, n));
    if (w + alphaT <= 0.0) return;
    double dl = th / (w + alphaT);
    b1.q = addRotation(b1.q, dl * applyInvInertia(b1, a1, n));
    if (b2) b2->q = addRotation(b2->q, -dl * applyInvInertia(*b2, a2, n));
}

} // namespace internal
} // namespace hairmesh
