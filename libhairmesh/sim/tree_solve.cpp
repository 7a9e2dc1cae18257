// SPDX-License-Identifier: Apache-2.0
// The joints of one tree solved together: one XPBD Newton step of all its ball joints and
// bend/twist springs at once, by block elimination on the tree (Deul et al. 2018, "Direct
// position-based solver for stiff rods"; Baraff 1996 for the linear-time elimination order).
//
// Unknowns: each link's correction (dx, dtheta) (6) and each joint's multipliers (3 positional,
// 3 angular). The XPBD system with lambda = 0 at the start of the sub-step (Macklin et al. 2016)
//     [  M   -G^T ] [ d ]   [ 0 ]
//     [ -G   -aT  ] [ l ] = [ C ]
// is symmetric, and its graph is the tree itself (link - joint - link ...), so eliminating from
// the tips to the root and substituting back is exact in O(links) with 6x6 blocks: one-pass
// Gauss-Seidel would leave stiff joints visibly soft and links stretched (measured: 1% stretch
// at 1/600 s sub-steps); this leaves the linearisation error only.
#include "sim/sim_internal.hpp"

#include <cmath>

namespace hairmesh {

namespace internal {
namespace {

using Mat6 = double[36];  // row-major
using Vec6 = double[6];

// Inverse of a symmetric 3x3 (row-major) by its adjugate.
inline void invert3(const double* m, double* o)
{
    double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
           c02 = m[3] * m[7] - m[4] * m[6];
    double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    double id = 1.0 / (std::abs(det) > 1e-300 ? det : 1e-300);
    o[0] = c00 * id;
    o[1] = (m[2] * m[7] - m[1] * m[8]) * id;
    o[2] = (m[1] * m[5] - m[2] * m[4]) * id;
    o[3] = c01 * id;
    o[4] = (m[0] * m[8] - m[2] * m[6]) * id;
    o[5] = (m[2] * m[3] - m[0] * m[5]) * id;
    o[6] = c02 * id;
    o[7] = (m[1] * m[6] - m[0] * m[7]) * id;
    o[8] = (m[0] * m[4] - m[1] * m[3]) * id;
}
inline void mul3(const double* a, const double* b, double* o)
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            o[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
}

// Inverse of an SPD 6x6 [[P, Q], [Q^T, S]] by 3x3 blocks: T = S - Q^T P^-1 Q,
// inv = [[P^-1 + K T^-1 K^T, -K T^-1], [-T^-1 K^T, T^-1]] with K = P^-1 Q.
void invertSpd(const double* a, double* inv)
{
    double P[9], Q[9], S[9], Pi[9], K[9], T[9], Ti[9], KT[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            P[i * 3 + j] = a[i * 6 + j];
            Q[i * 3 + j] = a[i * 6 + j + 3];
            S[i * 3 + j] = a[(i + 3) * 6 + j + 3];
        }
    invert3(P, Pi);
    mul3(Pi, Q, K);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            T[i * 3 + j] = S[i * 3 + j] - (Q[i] * K[j] + Q[3 + i] * K[3 + j] +
                                           Q[6 + i] * K[6 + j]);  // S - Q^T K
    invert3(T, Ti);
    mul3(K, Ti, KT);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double kk = KT[i * 3] * K[j * 3] + KT[i * 3 + 1] * K[j * 3 + 1] +
                        KT[i * 3 + 2] * K[j * 3 + 2];  // (K T^-1 K^T)_ij
            inv[i * 6 + j] = Pi[i * 3 + j] + kk;
            inv[i * 6 + j + 3] = -KT[i * 3 + j];
            inv[(j + 3) * 6 + i] = -KT[i * 3 + j];
            inv[(i + 3) * 6 + j + 3] = Ti[i * 3 + j];
        }
}

// The joint Jacobian blocks all have the form G = [[I, R], [0, I]] with R = -[r]x for the joint
// point's offset r from the body centre (G_self with the base offset, -G_parent with the
// parent's tip offset), so products with them are cross products, not 6x6 products.
// G v = (a + b x r, b); G^T v = (a, r x a + b) for v = (a, b).
inline void applyG(const Vec3& r, const double* v, double* out)
{
    Vec3 b(v[3], v[4], v[5]);
    Vec3 c = glm::cross(b, r);
    out[0] = v[0] + c.x;
    out[1] = v[1] + c.y;
    out[2] = v[2] + c.z;
    out[3] = v[3];
    out[4] = v[4];
    out[5] = v[5];
}
inline void applyGT(const Vec3& r, const double* v, double* out)
{
    Vec3 a(v[0], v[1], v[2]);
    Vec3 c = glm::cross(r, a);
    out[0] = v[0];
    out[1] = v[1];
    out[2] = v[2];
    out[3] = c.x + v[3];
    out[4] = c.y + v[4];
    out[5] = c.z + v[5];
}
// out = G X G^T (transpose = false) or G^T X G (true) for a symmetric X: the map applied to
// the columns of X, then to the columns of the (transposed) result.
void congruence(const Vec3& r, const double* x, double* out, bool transpose)
{
    double t[36], col[6], res[6];
    for (int j = 0; j < 6; ++j) {
        for (int i = 0; i < 6; ++i) col[i] = x[i * 6 + j];
        transpose ? applyGT(r, col, res) : applyG(r, col, res);
        for (int i = 0; i < 6; ++i) t[j * 6 + i] = res[i];  // row j of (M X)^T = X M^T
    }
    for (int j = 0; j < 6; ++j) {
        for (int i = 0; i < 6; ++i) col[i] = t[i * 6 + j];
        transpose ? applyGT(r, col, res) : applyG(r, col, res);
        for (int i = 0; i < 6; ++i) out[i * 6 + j] = res[i];
    }
}
void mulVec(const double* a, const double* v, double* out)
{
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int k = 0; k < 6; ++k) s += a[i * 6 + k] * v[k];
        out[i] = s;
    }
}

} // namespace

} // namespace internal

void Simulator::Impl::solveTreeDirect(std::size_t tree, double h, bool withContacts)
{
    using internal::Body;
    const int32_t first = treeOffsets[tree], last = treeOffsets[tree + 1];
    const double ih2 = 1.0 / (h * h);
    // Scratch for this tree only, per thread: ~1 KB a link stays in cache (one array for all
    // links measured 4x slower per link on 7,500 links).
    thread_local std::vector<internal::TreeScratch> local;
    if (local.size() < std::size_t(last - first)) local.resize(std::size_t(last - first));
    auto at = [&](int32_t link) -> internal::TreeScratch& { return local[link - first]; };
    const double aJoint = params.jointCompliance * ih2;

    // Blocks and right-hand sides.
    for (int32_t i = first; i < last; ++i) {
        const internal::Link& l = links[i];
        const Body& b = bodies[i];
        internal::TreeScratch& s = at(i);
        const Body* p = l.parentLink >= 0 ? &bodies[l.parentLink] : nullptr;
        Vec3 ab = internal::axisOf(b.q);
        s.rSelf = -b.halfLength * ab;
        // Body block: M = diag(m, m, m, I_world).
        double* d = s.bodyD;
        for (int k = 0; k < 36; ++k) d[k] = 0.0;
        double m = 1.0 / b.invMass, ip = 1.0 / b.invIPerp, ia = 1.0 / b.invIAxis;
        for (int k = 0; k < 3; ++k) d[k * 6 + k] = m;
        const double av[3] = {ab.x, ab.y, ab.z};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                d[(r + 3) * 6 + c + 3] = (r == c ? ip : 0.0) + (ia - ip) * av[r] * av[c];
        // Constraint: C = (base - parent tip, -phi).
        Vec3 target;
        internal::Quat frame;
        if (p) {
            s.rParent = p->halfLength * internal::axisOf(p->q);
            target = p->x + s.rParent;
            frame = p->q;
        } else {
            s.rParent = Vec3(0.0);
            target = anchors[l.anchor].position;
            frame = anchors[l.anchor].frame;
        }
        Vec3 cpos = (b.x + s.rSelf) - target;
        Vec3 phi = internal::rotationVector(
            internal::mul(internal::mul(frame, l.restRelative), internal::conj(b.q)));
        s.rhsJ[0] = cpos.x;
        s.rhsJ[1] = cpos.y;
        s.rhsJ[2] = cpos.z;
        s.rhsJ[3] = -phi.x;
        s.rhsJ[4] = -phi.y;
        s.rhsJ[5] = -phi.z;
        for (int k = 0; k < 6; ++k) s.rhsB[k] = 0.0;
        s.axis = ab;
        // A contact at the tip: a one-row constraint n . tip >= surface, C = -depth, with a
        // tiny compliance so it is a leaf to eliminate into the body block:
        //   D_B += Jc^T Jc / aC,  rhs_B += Jc^T depth / aC,  Jc = (n, r_tip x n).
        if (withContacts && contacts[i].depth > 0.0) {
            const Vec3 n = contacts[i].normal;
            const Vec3 rn = glm::cross(b.halfLength * ab, n);
            const double jc[6] = {n.x, n.y, n.z, rn.x, rn.y, rn.z};
            double w = b.invMass + glm::dot(rn, internal::applyInvInertia(b, ab, rn));
            double inv = 1.0 / (1e-6 * w);  // 1 / compliance: 99.9999% of the depth
            for (int r = 0; r < 6; ++r) {
                for (int c = 0; c < 6; ++c) d[r * 6 + c] += jc[r] * jc[c] * inv;
                s.rhsB[r] += jc[r] * contacts[i].depth * inv;
            }
        }
    }
    // Tips to root: eliminate each body into its joint, each joint into its parent body.
    // With G the joint's Jacobian on its own link and H = -(its Jacobian on the parent):
    //   joint block  -(aT + G inv(D_B) G^T),   rhs_J += G inv(D_B) rhs_B
    //   parent block D_P += H^T inv(-D_J) H,    rhs_P += H^T inv(-D_J) rhs_J
    for (int32_t i = last; i-- > first;) {
        internal::TreeScratch& s = at(i);
        const internal::Link& l = links[i];
        internal::invertSpd(s.bodyD, s.bodyInv);
        double neg[36], u[6], w[6];
        internal::congruence(s.rSelf, s.bodyInv, neg, false);
        const double av[3] = {s.axis.x, s.axis.y, s.axis.z};
        // A free direction (stiffness 0) gets a compliance a million times the link's largest
        // inverse inertia: its torque is 1e-6 of the motion's, and the block stays well
        // conditioned (an infinite one would swamp the other directions' digits).
        const double freeAlpha = 1e6 * bodies[i].invIAxis;
        const double aBend = kBend[i] > 0.0 ? ih2 / kBend[i] : freeAlpha;
        const double aTwist = kTwist[i] > 0.0 ? ih2 / kTwist[i] : freeAlpha;
        for (int k = 0; k < 3; ++k) neg[k * 6 + k] += aJoint;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                neg[(r + 3) * 6 + c + 3] +=
                    (r == c ? aBend : 0.0) + (aTwist - aBend) * av[r] * av[c];
        internal::mulVec(s.bodyInv, s.rhsB, u);
        internal::applyG(s.rSelf, u, w);
        for (int k = 0; k < 6; ++k) s.rhsJ[k] += w[k];
        internal::invertSpd(neg, s.jointInv);
        if (l.parentLink >= 0) {
            internal::TreeScratch& ps = at(l.parentLink);
            double add[36];
            internal::congruence(s.rParent, s.jointInv, add, true);
            for (int k = 0; k < 36; ++k) ps.bodyD[k] += add[k];
            internal::mulVec(s.jointInv, s.rhsJ, u);
            internal::applyGT(s.rParent, u, w);
            for (int k = 0; k < 6; ++k) ps.rhsB[k] += w[k];
        }
    }
    // Root to tips: lambda = -inv(-D_J) (rhs_J - H x_P), x = inv(D_B) (rhs_B + G^T lambda).
    for (int32_t i = first; i < last; ++i) {
        internal::TreeScratch& s = at(i);
        const internal::Link& l = links[i];
        double r[6], u[6];
        for (int k = 0; k < 6; ++k) r[k] = s.rhsJ[k];
        if (l.parentLink >= 0) {
            internal::applyG(s.rParent, at(l.parentLink).solB, u);
            for (int k = 0; k < 6; ++k) r[k] -= u[k];
        }
        internal::mulVec(s.jointInv, r, u);
        for (int k = 0; k < 6; ++k) u[k] = -u[k];
        internal::applyGT(s.rSelf, u, r);
        for (int k = 0; k < 6; ++k) r[k] += s.rhsB[k];
        internal::mulVec(s.bodyInv, r, s.solB);
    }
    for (int32_t i = first; i < last; ++i) {
        const internal::TreeScratch& s = at(i);
        Body& b = bodies[i];
        b.x += Vec3(s.solB[0], s.solB[1], s.solB[2]);
        b.q = internal::addRotation(b.q, Vec3(s.solB[3], s.solB[4], s.solB[5]));
    }
}

} // namespace hairmesh
