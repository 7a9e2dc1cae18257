// SPDX-License-Identifier: Apache-2.0
// Per-strand kernels of the styling pass on structure-of-arrays buffers. The loop bodies have
// no branches (selects and bit operations instead), so GCC vectorises them: two doubles a lane
// group at the SSE2 baseline, more where style.cpp dispatches to AVX2 / AVX-512 code. Every
// path runs the same IEEE operations in the same order on each point (no FMA: the style
// sources build with -ffp-contract=off; sqrt is correctly rounded), so the output is
// bit-identical whichever path runs, and the same for any thread count.
#pragma once

#include "style/style_internal.hpp"
#include "util/random.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

// Kernels are always inlined, so that each dispatch function of style.cpp gets its own
// instruction set's code of all of them.
#if defined(__GNUC__)
#define HAIRMESH_KERNEL inline __attribute__((always_inline))
#else
#define HAIRMESH_KERNEL inline
#endif

namespace hairmesh {
namespace internal {
namespace kernels {

constexpr double kTwo52 = 4503599627370496.0;      // 2^52: ulp 1
constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 * 2^52: x + it rounds x to an integer

HAIRMESH_KERNEL uint64_t bitsOf(double d)
{
    uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u;
}
HAIRMESH_KERNEL double fromBits(uint64_t u)
{
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
}

// sin and cos of x for |x| < 1e5 to about 1e-11 (measured against libm up to |x| = 1e5:
// Cody-Waite reduction by pi/2, Taylor polynomials on [-pi/4, pi/4]), without branches: the
// quadrant comes from the low bits of the rounding sum, bit masks swap sin and cos, and a sign
// bit flips them. Callers check the range and use libm outside it.
HAIRMESH_KERNEL void sinCosLane(double x, double& s, double& c)
{
    const double q = x * 0.63661977236758134308;
    const double rq = q + kRoundMagic;
    const uint64_t k = bitsOf(rq);  // low bits: round(q) mod 4 (two's complement)
    const double kd = rq - kRoundMagic;
    const double r = (x - kd * 1.57079632679489655800e+00) - kd * 6.12323399573676603587e-17;
    const double r2 = r * r;
    const double sr =
        r * (1.0 + r2 * (-1.0 / 6 +
                         r2 * (1.0 / 120 +
                               r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800))))));
    const double cr =
        1.0 +
        r2 * (-0.5 + r2 * (1.0 / 24 +
                           r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                                        r2 * (1.0 / 479001600))))));
    // Quadrants 0..3: (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr). The swap as a bit mask
    // (SSE2 has no 64-bit compare to select with).
    const uint64_t odd = uint64_t(0) - (k & 1);
    const uint64_t sb = bitsOf(sr), cb = bitsOf(cr);
    const uint64_t s0 = (cb & odd) | (sb & ~odd), c0 = (sb & odd) | (cb & ~odd);
    s = fromBits(s0 ^ ((k & 2) << 62));
    c = fromBits(c0 ^ (((k + 1) & 2) << 62));
}

// sn[j], cs[j] = sin, cos(w * x[j] + phase); libm where the argument is out of sinCosLane's
// range (or not finite).
HAIRMESH_KERNEL void sinCosArray(const double* __restrict x, std::size_t n, double w, double phase,
                                 double* __restrict sn, double* __restrict cs)
{
    for (std::size_t j = 0; j < n; ++j) sinCosLane(w * x[j] + phase, sn[j], cs[j]);
    // A separate scalar check: SSE2 cannot vectorise a loop with a flag reduction.
    for (std::size_t j = 0; j < n; ++j) {
        const double arg = w * x[j] + phase;
        if (!(std::abs(arg) < 1e5)) {
            sn[j] = std::sin(arg);
            cs[j] = std::cos(arg);
        }
    }
}

// The frame of one strand from its unstyled points b (n >= 2) and the bundle's interpolated
// face references r at the same points (the formulas of strandFrameVectors). Returns false,
// leaving garbage, when a tangent or a normal is degenerate anywhere (flag: scratch): the
// caller then uses strandFrameVectors, which has the fallbacks.
HAIRMESH_KERNEL bool frameSoA(const double* __restrict bx, const double* __restrict by,
                              const double* __restrict bz, std::size_t n,
                              const double* __restrict rx, const double* __restrict ry,
                              const double* __restrict rz, double eps2, double* __restrict tx,
                              double* __restrict ty, double* __restrict tz, double* __restrict nx,
                              double* __restrict ny, double* __restrict nz, double* __restrict qx,
                              double* __restrict qy, double* __restrict qz, double* __restrict flag)
{
    // Central differences, one-sided at the ends.
    tx[0] = bx[1] - bx[0];
    ty[0] = by[1] - by[0];
    tz[0] = bz[1] - bz[0];
    for (std::size_t j = 1; j + 1 < n; ++j) {
        tx[j] = bx[j + 1] - bx[j - 1];
        ty[j] = by[j + 1] - by[j - 1];
        tz[j] = bz[j + 1] - bz[j - 1];
    }
    tx[n - 1] = bx[n - 1] - bx[n - 2];
    ty[n - 1] = by[n - 1] - by[n - 2];
    tz[n - 1] = bz[n - 1] - bz[n - 2];
    for (std::size_t j = 0; j < n; ++j) {
        const double dl2 = tx[j] * tx[j] + ty[j] * ty[j] + tz[j] * tz[j];
        const double il = 1.0 / std::sqrt(dl2);
        const double Tx = tx[j] * il, Ty = ty[j] * il, Tz = tz[j] * il;
        const double d = rx[j] * Tx + ry[j] * Ty + rz[j] * Tz;
        double Nx = rx[j] - d * Tx, Ny = ry[j] - d * Ty, Nz = rz[j] - d * Tz;
        const double nl = Nx * Nx + Ny * Ny + Nz * Nz;
        // Per point, not a reduction (which SSE2 cannot vectorise); scanned below.
        flag[j] = dl2 > eps2 && nl >= 1e-16 ? 0.0 : 1.0;
        const double in = 1.0 / std::sqrt(nl);
        Nx *= in;
        Ny *= in;
        Nz *= in;
        tx[j] = Tx;
        ty[j] = Ty;
        tz[j] = Tz;
        nx[j] = Nx;
        ny[j] = Ny;
        nz[j] = Nz;
        qx[j] = Ty * Nz - Tz * Ny;
        qy[j] = Tz * Nx - Tx * Nz;
        qz[j] = Tx * Ny - Ty * Nx;
    }
    for (std::size_t j = 0; j < n; ++j)
        if (flag[j] != 0.0) return false;
    return true;
}

// out[j] = scale * ramp(t[j]) for ascending t, the values of Ramp::evaluate's formula as in
// evaluateRamp; branch-free for the common one-segment ramps.
HAIRMESH_KERNEL void rampArray(const Ramp& r, const double* __restrict t, std::size_t n,
                               double scale, double* __restrict out)
{
    if (r.t.size() == 2 && r.t[1] > r.t[0]) {
        const double t0 = r.t[0], t1 = r.t[1], v0 = r.v[0];
        const double slope = (r.v[1] - r.v[0]) / (t1 - t0);
        const double vFirst = scale * v0, vLast = scale * r.v[1];
        for (std::size_t j = 0; j < n; ++j) {
            const double x = t[j];
            const double mid = scale * (v0 + (x - t0) * slope);
            out[j] = x <= t0 ? vFirst : (x >= t1 ? vLast : mid);
        }
        return;
    }
    evaluateRamp(r, t, n, scale, out);
}

// One octave of value noise: its frequency, amplitude (normalisation included), offset and
// stream hash.
struct NoiseOctave {
    double freq, amp, offset;
    uint64_t base;
};

// The octaves of addFractalNoise; returns their count.
HAIRMESH_KERNEL int32_t noiseOctaves(NoiseOctave* oc, uint64_t seed, uint64_t stream,
                                     int32_t octaves, double lacunarity, double gain, double scale)
{
    double var = 0.0, g = 1.0;
    for (int32_t o = 0; o < octaves; ++o, g *= gain) var += g * g;
    const double norm = scale / std::sqrt(var * kValueNoiseVariance);
    double freq = 1.0, amp = 1.0;
    for (int32_t o = 0; o < octaves; ++o, freq *= lacunarity, amp *= gain) {
        const uint64_t st = stream * 64 + uint64_t(o);
        // A random offset per octave (and stream) decorrelates octaves and strands and makes
        // the position inside a lattice cell uniform.
        oc[o].offset = 1024.0 + 1024.0 * uniform01(seed, st, ~uint64_t(0));
        oc[o].base = mix64(mix64(seed) ^ (st * 0xd1b54a32d192ed03ull));
        oc[o].freq = freq;
        oc[o].amp = amp * norm;
    }
    return octaves;
}

// How the lattice hashes of a noise octave are computed; the same bits either way. Lanes: in
// the vector loop (AVX-512DQ has 64-bit products); Scalar: in a scalar loop between two vector
// ones (SSE2 and AVX2, whose emulated 64-bit vector products cost more than scalar ones).
enum class HashMode { Lanes, Scalar };

// One multiply-xorshift round pair on the hoisted stream hash: a lattice value pair (the two
// 32-bit halves, one per axis) costs one 64-bit mix.
HAIRMESH_KERNEL uint64_t latticeHash(uint64_t base, uint64_t k)
{
    uint64_t h = (base ^ k) * 0xbf58476d1ce4e5b9ull;
    h ^= h >> 31;
    h *= 0x94d049bb133111ebull;
    return h ^ (h >> 29);
}

// 32 random bits (hi or lo half of h) as a lattice value in [-1, 1): double(v) * 2^-31 - 1,
// through the exponent of 2^52 (exact, and vectorisable without 64-bit conversions).
HAIRMESH_KERNEL double latticeValue(uint64_t v32)
{
    return (fromBits(v32 | 0x4330000000000000ull) - kTwo52) * (2.0 / 4294967296.0) - 1.0;
}

// floor(p) for 0 <= p < 2^51, branch-free: p rounded to an integer, less one where that is
// above p.
HAIRMESH_KERNEL double floorLane(double p)
{
    const double rn = (p + kTwo52) - kTwo52;
    return rn > p ? rn - 1.0 : rn;
}
// An integer-valued 0 <= kd < 2^52 as an integer (its mantissa bits below 2^52).
HAIRMESH_KERNEL uint64_t integerBits(double kd) { return bitsOf(kd + kTwo52) & 0xfffffffffffffull; }
HAIRMESH_KERNEL double fade(double u) { return u * u * u * (u * (u * 6.0 - 15.0) + 10.0); }

// sa[j] (and sb[j]) += the octave's value noise at x[j], for 0 <= x * freq + offset < 2^51,
// n <= 64.
template <bool kTwo, HashMode kMode>
HAIRMESH_KERNEL void noiseOctaveLanes(const NoiseOctave& q, const double* __restrict x,
                                      std::size_t n, double* __restrict sa, double* __restrict sb)
{
    const double freq = q.freq, offset = q.offset, amp = q.amp;
    const uint64_t base = q.base;
    if (kMode == HashMode::Lanes) {
        for (std::size_t j = 0; j < n; ++j) {
            const double p = x[j] * freq + offset;
            const double kd = floorLane(p);
            const uint64_t k = integerBits(kd);
            const uint64_t h0 = latticeHash(base, k), h1 = latticeHash(base, k + 1);
            const double f = fade(p - kd);
            const double a0 = latticeValue(h0 >> 32), a1 = latticeValue(h1 >> 32);
            sa[j] += amp * (a0 + f * (a1 - a0));
            if (kTwo) {
                const double b0 = latticeValue(h0 & 0xffffffffull);
                const double b1 = latticeValue(h1 & 0xffffffffull);
                sb[j] += amp * (b0 + f * (b1 - b0));
            }
        }
        return;
    }
    uint64_t K[64], H0[64], H1[64];
    double F[64];
    for (std::size_t j = 0; j < n; ++j) {
        const double p = x[j] * freq + offset;
        const double kd = floorLane(p);
        K[j] = integerBits(kd);
        F[j] = fade(p - kd);
    }
    for (std::size_t j = 0; j < n; ++j) {
        uint64_t k = K[j];
#if defined(__GNUC__)
        __asm__("" : "+r"(k));  // keeps this loop scalar
#endif
        H0[j] = latticeHash(base, k);
        H1[j] = latticeHash(base, k + 1);
    }
    for (std::size_t j = 0; j < n; ++j) {
        const double f = F[j];
        const double a0 = latticeValue(H0[j] >> 32), a1 = latticeValue(H1[j] >> 32);
        sa[j] += amp * (a0 + f * (a1 - a0));
        if (kTwo) {
            const double b0 = latticeValue(H0[j] & 0xffffffffull);
            const double b1 = latticeValue(H1[j] & 0xffffffffull);
            sb[j] += amp * (b0 + f * (b1 - b0));
        }
    }
}

// The same for any non-negative position (the lattice index wraps modulo 2^64 where p is beyond
// the integers of a double); the slow path for huge frequencies or lengths.
template <bool kTwo>
HAIRMESH_KERNEL void noiseOctaveScalar(const NoiseOctave& q, const double* x, std::size_t n,
                                       double* sa, double* sb)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double p = x[j] * q.freq + q.offset;
        const double kd = std::floor(p);
        const uint64_t k = kd < 9.2e18 ? uint64_t(int64_t(kd)) : 0;  // NaN: 0
        const uint64_t h0 = latticeHash(q.base, k), h1 = latticeHash(q.base, k + 1);
        const double f = fade(p - kd);
        const double a0 = latticeValue(h0 >> 32), a1 = latticeValue(h1 >> 32);
        sa[j] += q.amp * (a0 + f * (a1 - a0));
        if (kTwo) {
            const double b0 = latticeValue(h0 & 0xffffffffull);
            const double b1 = latticeValue(h1 & 0xffffffffull);
            sb[j] += q.amp * (b0 + f * (b1 - b0));
        }
    }
}

// addFractalNoise (style_internal.hpp): per block of points, the octaves summed in order into
// a zeroed block, then added to the output.
template <bool kTwo, HashMode kMode = HashMode::Scalar>
HAIRMESH_KERNEL void fractalNoise(double* __restrict outA, double* __restrict outB,
                                  const double* __restrict x, std::size_t n, uint64_t seed,
                                  uint64_t stream, int32_t octaves, double lacunarity, double gain,
                                  double scale)
{
    NoiseOctave oc[16];
    noiseOctaves(oc, seed, stream, octaves, lacunarity, gain, scale);
    constexpr std::size_t kBlock = 64;
    double sa[kBlock], sb[kBlock];
    for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
        const std::size_t m = std::min(kBlock, n - j0);
        for (std::size_t j = 0; j < m; ++j) sa[j] = sb[j] = 0.0;
        const double* xb = x + j0;
        for (int32_t o = 0; o < octaves; ++o) {
            // x ascends: its last value bounds the block (NaN takes the slow path).
            if (xb[m - 1] * oc[o].freq + oc[o].offset < 2251799813685248.0 &&
                xb[0] * oc[o].freq + oc[o].offset >= 0.0)
                noiseOctaveLanes<kTwo, kMode>(oc[o], xb, m, sa, sb);
            else
                noiseOctaveScalar<kTwo>(oc[o], xb, m, sa, sb);
        }
        for (std::size_t j = 0; j < m; ++j) outA[j0 + j] += sa[j];
        if (kTwo)
            for (std::size_t j = 0; j < m; ++j) outB[j0 + j] += sb[j];
    }
}

// seg[j] = |p[j] - p[j - 1]| for j >= 1.
HAIRMESH_KERNEL void segmentLengths(const double* __restrict px, const double* __restrict py,
                                    const double* __restrict pz, std::size_t n,
                                    double* __restrict seg)
{
    for (std::size_t j = 1; j < n; ++j) {
        const double dx = px[j] - px[j - 1], dy = py[j] - py[j - 1], dz = pz[j] - pz[j - 1];
        seg[j] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
}

// p[j] += (a[j] r cs[j]) N[j] + (a[j] r sn[j]) B[j]: curl.
HAIRMESH_KERNEL void addCircle(double* __restrict px, double* __restrict py, double* __restrict pz,
                               const double* __restrict nx, const double* __restrict ny,
                               const double* __restrict nz, const double* __restrict qx,
                               const double* __restrict qy, const double* __restrict qz,
                               const double* __restrict a, double r, const double* __restrict sn,
                               const double* __restrict cs, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double ar = a[j] * r;
        const double cu = ar * cs[j], cv = ar * sn[j];
        px[j] += cu * nx[j] + cv * qx[j];
        py[j] += cu * ny[j] + cv * qy[j];
        pz[j] += cu * nz[j] + cv * qz[j];
    }
}

// p[j] += (a[j] A sn[j] cp) N[j] + (a[j] A sn[j] sp) B[j]: wave.
HAIRMESH_KERNEL void addWave(double* __restrict px, double* __restrict py, double* __restrict pz,
                             const double* __restrict nx, const double* __restrict ny,
                             const double* __restrict nz, const double* __restrict qx,
                             const double* __restrict qy, const double* __restrict qz,
                             const double* __restrict a, double A, const double* __restrict sn,
                             double cp, double sp, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double d = a[j] * A * sn[j];
        const double cu = d * cp, cv = d * sp;
        px[j] += cu * nx[j] + cv * qx[j];
        py[j] += cu * ny[j] + cv * qy[j];
        pz[j] += cu * nz[j] + cv * qz[j];
    }
}

// p[j] += (a[j] amp u[j]) N[j] + (a[j] amp v[j]) B[j]: frizz, noise, strays.
HAIRMESH_KERNEL void addNoise(double* __restrict px, double* __restrict py, double* __restrict pz,
                              const double* __restrict nx, const double* __restrict ny,
                              const double* __restrict nz, const double* __restrict qx,
                              const double* __restrict qy, const double* __restrict qz,
                              const double* __restrict a, double amp, const double* __restrict u,
                              const double* __restrict v, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double A = a[j] * amp;
        const double cu = A * u[j], cv = A * v[j];
        px[j] += cu * nx[j] + cv * qx[j];
        py[j] += cu * ny[j] + cv * qy[j];
        pz[j] += cu * nz[j] + cv * qz[j];
    }
}

// p[j] += (a[j] amp w[j]) T[j]: noise along the strand.
HAIRMESH_KERNEL void addAlong(double* __restrict px, double* __restrict py, double* __restrict pz,
                              const double* __restrict tx, const double* __restrict ty,
                              const double* __restrict tz, const double* __restrict a, double amp,
                              const double* __restrict w, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double d = a[j] * amp * w[j];
        px[j] += d * tx[j];
        py[j] += d * ty[j];
        pz[j] += d * tz[j];
    }
}

// p[j] += c (C[j] - p[j]), c = min(1, a[j] tightness) (1 - spread t[j]): clump.
HAIRMESH_KERNEL void clumpTowards(double* __restrict px, double* __restrict py,
                                  double* __restrict pz, const double* __restrict cx,
                                  const double* __restrict cy, const double* __restrict cz,
                                  const double* __restrict a, const double* __restrict t,
                                  double tightness, double spread, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        const double at = a[j] * tightness;
        const double c = (at < 1.0 ? at : 1.0) * (1.0 - spread * t[j]);
        px[j] += c * (cx[j] - px[j]);
        py[j] += c * (cy[j] - py[j]);
        pz[j] += c * (cz[j] - pz[j]);
    }
}

// Twist: p[j] = C[j] + p[j] - C[j] rotated about the unit centre tangent by the angle whose
// sin and cos are sn[j], cs[j] (Rodrigues' formula); points where the centre curve has no
// tangent stay. d*: scratch.
HAIRMESH_KERNEL void twistAround(double* __restrict px, double* __restrict py,
                                 double* __restrict pz, const double* __restrict cx,
                                 const double* __restrict cy, const double* __restrict cz,
                                 const double* __restrict sn, const double* __restrict cs,
                                 double* __restrict dx, double* __restrict dy,
                                 double* __restrict dz, std::size_t n)
{
    // The centre's tangent: central differences, one-sided at the ends.
    dx[0] = cx[1] - cx[0];
    dy[0] = cy[1] - cy[0];
    dz[0] = cz[1] - cz[0];
    for (std::size_t j = 1; j + 1 < n; ++j) {
        dx[j] = cx[j + 1] - cx[j - 1];
        dy[j] = cy[j + 1] - cy[j - 1];
        dz[j] = cz[j + 1] - cz[j - 1];
    }
    dx[n - 1] = cx[n - 1] - cx[n - 2];
    dy[n - 1] = cy[n - 1] - cy[n - 2];
    dz[n - 1] = cz[n - 1] - cz[n - 2];
    for (std::size_t j = 0; j < n; ++j) {
        const double dl = std::sqrt(dx[j] * dx[j] + dy[j] * dy[j] + dz[j] * dz[j]);
        const double ax = dx[j] / dl, ay = dy[j] / dl, az = dz[j] / dl;
        const double vx = px[j] - cx[j], vy = py[j] - cy[j], vz = pz[j] - cz[j];
        const double c = cs[j], s = sn[j];
        const double d = vx * ax + vy * ay + vz * az;
        const double xx = ay * vz - az * vy, xy = az * vx - ax * vz, xz = ax * vy - ay * vx;
        const double e = d * (1.0 - c);
        const double rx = cx[j] + (vx * c + xx * s + ax * e);
        const double ry = cy[j] + (vy * c + xy * s + ay * e);
        const double rz = cz[j] + (vz * c + xz * s + az * e);
        const bool turn = dl > 0.0;
        px[j] = turn ? rx : px[j];
        py[j] = turn ? ry : py[j];
        pz[j] = turn ? rz : pz[j];
    }
}

}  // namespace kernels
}  // namespace internal
}  // namespace hairmesh
