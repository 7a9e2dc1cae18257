// SPDX-License-Identifier: Apache-2.0
// Depositing one strand segment (a truncated cone) into voxels, with no OpenVDB type: the sink
// receives (i, j, k, hair volume in mesh units^3). Index space: voxel (i, j, k) is centred on
// (i, j, k) * h, so it covers [i - 1/2, i + 1/2) along x.
//
// Thin segments (radius below a voxel): the cross-section is replaced by a box filter one voxel
// wide, so a voxel receives the overlap of the widened strand, which is the segment's line
// integral against trilinear (tent) weights. The segment is clipped at the integer planes where
// those weights change formula; on each piece the weights are linear in the parameter and the
// area pi r(t)^2 quadratic, so 3-point Gauss-Legendre integrates the piece exactly.
// Thick segments: the cross-section is sampled by K parallel sub-lines (a sunflower pattern of
// equal areas), each clipped exactly at voxel faces and carrying 1/K of the area: the true
// overlap of cone and voxels as K grows (K is chosen for sub-line spacing h / 8).
// Either way the deposits sum to pi L (r0^2 + r0 r1 + r1^2) / 3 (times the weight).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hairmesh {
namespace internal {

struct SegmentIn {
    double p0[3], p1[3]; // end points, world units
    double r0, r1;       // end radii, world units
    double weight;       // strands this segment stands for (1 for real strands)
};

// Parameters t in (0, 1) where coordinate a of p0 + t (p1 - p0) crosses offset + integer,
// appended to ts (unsorted). Index coordinates.
inline void planeCrossings(double a0, double a1, double offset, double* ts, int& n, int cap)
{
    const double d = a1 - a0;
    if (std::abs(d) < 1e-300) return;
    double lo = std::min(a0, a1) - offset, hi = std::max(a0, a1) - offset;
    for (double k = std::floor(lo) + 1.0; k < hi && n < cap; k += 1.0) {
        double t = (k + offset - a0) / d;
        if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
}

// Split [0, 1] at the crossings of every axis with the planes offset + integer; calls
// piece(ta, tb) in order. Uses the stack for up to `cap` crossings, heap beyond.
template <typename Piece>
void forEachPiece(const double q0[3], const double q1[3], double offset, Piece&& piece)
{
    double span = std::abs(q1[0] - q0[0]) + std::abs(q1[1] - q0[1]) + std::abs(q1[2] - q0[2]);
    const int need = int(std::min(span + 6.0, 4.0e6));
    double stackTs[256];
    double* ts = stackTs;
    double* heap = nullptr;
    if (need > 256) ts = heap = new double[std::size_t(need)];
    int n = 0;
    for (int a = 0; a < 3; ++a)
        planeCrossings(q0[a], q1[a], offset, ts, n, need);
    std::sort(ts, ts + n);
    double ta = 0.0;
    for (int i = 0; i <= n; ++i) {
        double tb = i < n ? ts[i] : 1.0;
        if (tb > ta) piece(ta, tb);
        ta = tb;
    }
    delete[] heap;
}

// Deposit one segment; h is the voxel edge, sink(i, j, k, volume).
template <typename Sink> void depositSegment(const SegmentIn& s, double h, Sink&& sink)
{
    const double inv = 1.0 / h;
    double d[3] = {s.p1[0] - s.p0[0], s.p1[1] - s.p0[1], s.p1[2] - s.p0[2]};
    const double L = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(L > 0.0)) return;
    const double pi = 3.14159265358979323846;
    const double dr = s.r1 - s.r0;
    // Integral over [ta, tb] of pi r(t)^2 L (times the weight).
    auto areaIntegral = [&](double ta, double tb) {
        auto F = [&](double t) {
            return s.r0 * s.r0 * t + s.r0 * dr * t * t + dr * dr * t * t * t / 3.0;
        };
        return pi * L * s.weight * (F(tb) - F(ta));
    };
    if (std::max(s.r0, s.r1) < h) {
        double q0[3], q1[3];
        for (int a = 0; a < 3; ++a) {
            q0[a] = s.p0[a] * inv;
            q1[a] = s.p1[a] * inv;
        }
        // 3-point Gauss-Legendre on [0, 1].
        static const double gx[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
        static const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
        forEachPiece(q0, q1, 0.0, [&](double ta, double tb) {
            const double tm = 0.5 * (ta + tb);
            int base[3];
            for (int a = 0; a < 3; ++a)
                base[a] = int(std::floor(q0[a] + (q1[a] - q0[a]) * tm));
            double w[8] = {0, 0, 0, 0, 0, 0, 0, 0};
            for (int g = 0; g < 3; ++g) {
                const double t = ta + (tb - ta) * gx[g];
                const double r = s.r0 + dr * t;
                const double m = gw[g] * (tb - ta) * pi * r * r * L * s.weight;
                double f[3];
                for (int a = 0; a < 3; ++a) {
                    f[a] = q0[a] + (q1[a] - q0[a]) * t - base[a];
                    f[a] = std::min(1.0, std::max(0.0, f[a]));
                }
                for (int c = 0; c < 8; ++c) {
                    const double wx = (c & 1) ? f[0] : 1.0 - f[0];
                    const double wy = (c & 2) ? f[1] : 1.0 - f[1];
                    const double wz = (c & 4) ? f[2] : 1.0 - f[2];
                    w[c] += m * wx * wy * wz;
                }
            }
            for (int c = 0; c < 8; ++c)
                if (w[c] != 0.0)
                    sink(base[0] + (c & 1), base[1] + ((c >> 1) & 1), base[2] + ((c >> 2) & 1),
                         w[c]);
        });
        return;
    }
    // Thick: K sub-lines across the cross-section, an orthonormal frame (e1, e2) around d.
    double u[3] = {d[0] / L, d[1] / L, d[2] / L};
    double e1[3];
    if (std::abs(u[0]) < 0.6) {
        e1[0] = 0.0;
        e1[1] = u[2];
        e1[2] = -u[1];
    } else {
        e1[0] = -u[2];
        e1[1] = 0.0;
        e1[2] = u[0];
    }
    double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (double& x : e1)
        x /= n1;
    double e2[3] = {u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2],
                    u[0] * e1[1] - u[1] * e1[0]};
    const double rmax = std::max(s.r0, s.r1);
    const double spacing = h / 8.0;
    const int K = std::max(16, int(std::ceil(pi * rmax * rmax / (spacing * spacing))));
    const double golden = pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < K; ++k) {
        const double rho = std::sqrt((k + 0.5) / K), phi = golden * k;
        const double cx = rho * std::cos(phi), cy = rho * std::sin(phi);
        double q0[3], q1[3];
        for (int a = 0; a < 3; ++a) {
            q0[a] = (s.p0[a] + s.r0 * (cx * e1[a] + cy * e2[a])) * inv;
            q1[a] = (s.p1[a] + s.r1 * (cx * e1[a] + cy * e2[a])) * inv;
        }
        forEachPiece(q0, q1, 0.5, [&](double ta, double tb) {
            const double tm = 0.5 * (ta + tb);
            int v[3];
            for (int a = 0; a < 3; ++a)
                v[a] = int(std::floor(q0[a] + (q1[a] - q0[a]) * tm + 0.5));
            sink(v[0], v[1], v[2], areaIntegral(ta, tb) / K);
        });
    }
}

// The voxels a segment may touch, for memory estimates.
inline double segmentVoxelEstimate(const SegmentIn& s, double h)
{
    double dx = s.p1[0] - s.p0[0], dy = s.p1[1] - s.p0[1], dz = s.p1[2] - s.p0[2];
    double L = std::sqrt(dx * dx + dy * dy + dz * dz);
    double across = std::max(s.r0, s.r1) < h ? 2.0 : 2.0 * std::max(s.r0, s.r1) / h + 2.0;
    return (L / h + 1.0) * across * across;
}

} // namespace internal
} // namespace hairmesh
