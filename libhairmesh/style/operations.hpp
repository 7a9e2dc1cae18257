// SPDX-License-Identifier: Apache-2.0
// The styling operations: each is a row of the table (op_table.hpp: name, fields with their
// defaults, flags, default ramp) beside its kernel, and `Operations` lists them. Adding an
// operation is one struct here, its name in `Operations`, its StyleOpType value, a test and
// a line of docs/styling.md (tests/test_style.cpp checks the docs against the table).
//
// The kernels run inside the per-instruction-set functions of style.cpp: applyOperation makes
// one direct, always-inlined call per row, so each of those functions compiles every kernel for
// its own instruction set (a function-pointer table would run the baseline build of them).
#pragma once

#include "style/op_table.hpp"
#include "style/work.hpp"

#include <cmath>

namespace hairmesh {
namespace internal {
namespace ops {

using kernels::HashMode;

// p += a r (cos(2 pi f s + phi) N + sin(...) B): a helix around the strand.
struct Curl {
    static constexpr OpRow kRow{StyleOpType::Curl,
                                "curl",
                                {{"radius", 0.1}, {"frequency", 1.0}, {"variation", 0.0}},
                                kNeedsFrame,
                                DefaultRamp::FadeIn};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        const StyleOp& op = in.op;
        double* const* v = s.v;
        const std::size_t i = s.index, n = s.n;
        const uint64_t sd = in.seed;
        const double r =
            op.radius * (1.0 + op.variation * (2.0 * uniform01(sd, kRadius, i) - 1.0));
        const double uf = uniform01(sd, kFrequency, i);
        const double f = op.frequency * (1.0 + op.variation * (2.0 * uf - 1.0));
        const double ph = kTwoPi * uniform01(sd, kPhase, i);
        kernels::sinCosArray(v[Work::kS], n, kTwoPi * f, ph, v[Work::kU], v[Work::kV]);
        kernels::addCircle(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kNx], v[Work::kNy],
                           v[Work::kNz], v[Work::kQx], v[Work::kQy], v[Work::kQz], v[Work::kA], r,
                           v[Work::kU], v[Work::kV], n);
    }
};

// p += a A sin(2 pi f s + phi) (cos psi N + sin psi B): a planar wave.
struct Wave {
    static constexpr OpRow kRow{StyleOpType::Wave,
                                "wave",
                                {{"amplitude", 0.3},
                                 {"frequency", 0.5},
                                 {"variation", 0.0},
                                 {"angle", 0.0},
                                 {"angleVariation", 0.0}},
                                kNeedsFrame,
                                DefaultRamp::FadeIn};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        const StyleOp& op = in.op;
        double* const* v = s.v;
        const std::size_t i = s.index, n = s.n;
        const uint64_t sd = in.seed;
        const double A =
            op.amplitude * (1.0 + op.variation * (2.0 * uniform01(sd, kRadius, i) - 1.0));
        const double uf = uniform01(sd, kFrequency, i);
        const double f = op.frequency * (1.0 + op.variation * (2.0 * uf - 1.0));
        const double ph = kTwoPi * uniform01(sd, kPhase, i);
        const double psi =
            (op.angle + op.angleVariation * (2.0 * uniform01(sd, kAngle, i) - 1.0)) *
            (kTwoPi / 360.0);
        const double cp = std::cos(psi), sp = std::sin(psi);
        kernels::sinCosArray(v[Work::kS], n, kTwoPi * f, ph, v[Work::kU], v[Work::kV]);
        kernels::addWave(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kNx], v[Work::kNy],
                         v[Work::kNz], v[Work::kQx], v[Work::kQy], v[Work::kQz], v[Work::kA], A,
                         v[Work::kU], cp, sp, n);
    }
};

// Fractal noise across the strand (N, B), with kThree along T too and a share `correlation`
// common to the bundle; kStrays: only a `fraction` of the strands.
template <HashMode kHash, bool kThree, bool kStrays>
HAIRMESH_KERNEL void addStrandNoise(StrandState& s, const OpInput& in)
{
    const StyleOp& op = in.op;
    double* const* v = s.v;
    const std::size_t i = s.index, n = s.n;
    const uint64_t sd = in.seed;
    if (kStrays && !(uniform01(sd, kStray, i) < op.fraction)) return;
    double* const U = v[Work::kU];
    double* const V = v[Work::kV];
    double* const W = v[Work::kW];
    double* const X = v[Work::kX];
    const double* const S = v[Work::kS];
    for (std::size_t j = 0; j < n; ++j) X[j] = S[j] * op.frequency;
    std::fill(U, U + n, 0.0);
    std::fill(V, V + n, 0.0);
    if (kThree) std::fill(W, W + n, 0.0);
    const uint64_t ss = hash3(sd, kNoiseSeed, i);
    const double c = kThree ? op.correlation : 0.0;
    const double own = std::sqrt(1.0 - c), shared = std::sqrt(c);
    const uint64_t bs = hash3(sd, kBundleNoise, uint64_t(s.bundle));
    if (own > 0.0) {
        kernels::fractalNoise<true, kHash>(U, V, X, n, ss, 0, op.octaves, op.lacunarity, op.gain,
                                           own);
        if (kThree)
            kernels::fractalNoise<false, kHash>(W, nullptr, X, n, ss, 1, op.octaves,
                                                op.lacunarity, op.gain, own);
    }
    if (shared > 0.0) {
        kernels::fractalNoise<true, kHash>(U, V, X, n, bs, 0, op.octaves, op.lacunarity, op.gain,
                                           shared);
        kernels::fractalNoise<false, kHash>(W, nullptr, X, n, bs, 1, op.octaves, op.lacunarity,
                                            op.gain, shared);
    }
    kernels::addNoise(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kNx], v[Work::kNy],
                      v[Work::kNz], v[Work::kQx], v[Work::kQy], v[Work::kQz], v[Work::kA],
                      op.amplitude, U, V, n);
    if (kThree)
        kernels::addAlong(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kTx], v[Work::kTy],
                          v[Work::kTz], v[Work::kA], op.amplitude, W, n);
}

struct Frizz {
    static constexpr OpRow kRow{StyleOpType::Frizz,
                                "frizz",
                                {{"amplitude", 0.05},
                                 {"frequency", 4.0},
                                 {"octaves", 3.0},
                                 {"lacunarity", 2.0},
                                 {"gain", 0.5}},
                                kNeedsFrame,
                                DefaultRamp::FadeIn};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        addStrandNoise<kHash, false, false>(s, in);
    }
};

struct Noise {
    static constexpr OpRow kRow{StyleOpType::Noise,
                                "noise",
                                {{"amplitude", 0.1},
                                 {"frequency", 0.5},
                                 {"octaves", 3.0},
                                 {"lacunarity", 2.0},
                                 {"gain", 0.5},
                                 {"correlation", 0.0}},
                                kNeedsFrame,
                                DefaultRamp::FadeIn};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        addStrandNoise<kHash, true, false>(s, in);
    }
};

// P += c (C - P), c = min(1, a tightness) (1 - tipSpread t): towards the centre curve C.
struct Clump {
    static constexpr OpRow kRow{StyleOpType::Clump,
                                "clump",
                                {{"tightness", 0.5}, {"tipSpread", 0.0}, {"clumps", 0.0}},
                                kUsesCentres,
                                DefaultRamp::Linear};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        double* const* v = s.v;
        if (!loadCentre(v[Work::kCx], v[Work::kCy], v[Work::kCz], *in.centres, s.index, s.n,
                        s.tipIndex))
            return;
        kernels::clumpTowards(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kCx],
                              v[Work::kCy], v[Work::kCz], v[Work::kA], v[Work::kT],
                              in.op.tightness, in.op.tipSpread, s.n);
    }
};

// Cut to keep * the current (styled) length, the tip interpolated on its segment.
struct Length {
    static constexpr OpRow kRow{StyleOpType::Length,
                                "length",
                                {{"fraction", 1.0}, {"variation", 0.0}},
                                kCuts,
                                DefaultRamp::One};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        const StyleOp& op = in.op;
        double* const* v = s.v;
        const std::size_t n = s.n;
        double* const seg = v[Work::kSeg];
        double keep = op.fraction * (1.0 - op.variation * uniform01(in.seed, kCut, s.index));
        keep = 1.0 - std::min(1.0, in.weight) * (1.0 - keep);
        if (keep >= 1.0) return;
        kernels::segmentLengths(v[Work::kPx], v[Work::kPy], v[Work::kPz], n, seg);
        double L = 0.0;
        for (std::size_t j = 1; j < n; ++j) L += seg[j];
        const double target = keep * L;
        double acc = 0.0;
        std::size_t j = 1;
        double u = 1.0;
        for (; j < n; ++j) {
            const double sj = seg[j];
            if (acc + sj >= target) {
                u = sj > 0.0 ? (target - acc) / sj : 0.0;
                break;
            }
            acc += sj;
        }
        if (j >= n) return;  // rounding: nothing to cut
        // The new tip lies u of the way along segment (j-1, j); every per-point quantity of
        // the tip is interpolated the same way.
        auto lerp = [u](const auto& x0, const auto& x1) { return x0 + u * (x1 - x0); };
        store3(v, Work::kPx, j, lerp(load3(v, Work::kPx, j - 1), load3(v, Work::kPx, j)));
        if (s.haveFrame) {
            const Vec3 T =
                glm::normalize(lerp(load3(v, Work::kTx, j - 1), load3(v, Work::kTx, j)));
            const Vec3 nn = lerp(load3(v, Work::kNx, j - 1), load3(v, Work::kNx, j));
            const Vec3 N = glm::normalize(nn - glm::dot(nn, T) * T);
            store3(v, Work::kTx, j, T);
            store3(v, Work::kNx, j, N);
            store3(v, Work::kQx, j, glm::cross(T, N));
        }
        double* const S = v[Work::kS];
        double* const t = v[Work::kT];
        S[j] = lerp(S[j - 1], S[j]);
        t[j] = lerp(t[j - 1], t[j]);
        const double jIndex = j + 1 == n ? s.tipIndex : double(j);
        s.tipIndex = double(j - 1) + u * (jIndex - double(j - 1));
        float* const w = s.widths;
        w[j] = float(w[j - 1] + u * (w[j] - w[j - 1]));
        s.n = j + 1;
    }
};

// Rotate P about the centre curve (axis: its tangent) by 2 pi turns a(t).
struct Twist {
    static constexpr OpRow kRow{StyleOpType::Twist,
                                "twist",
                                {{"turns", 1.0}, {"clumps", 0.0}},
                                kUsesCentres,
                                DefaultRamp::Linear};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        double* const* v = s.v;
        const std::size_t n = s.n;
        if (!loadCentre(v[Work::kCx], v[Work::kCy], v[Work::kCz], *in.centres, s.index, n,
                        s.tipIndex))
            return;
        kernels::sinCosArray(v[Work::kA], n, kTwoPi * in.op.turns, 0.0, v[Work::kU],
                             v[Work::kV]);
        kernels::twistAround(v[Work::kPx], v[Work::kPy], v[Work::kPz], v[Work::kCx],
                             v[Work::kCy], v[Work::kCz], v[Work::kU], v[Work::kV], v[Work::kX],
                             v[Work::kW], v[Work::kSeg], n);
    }
};

// Fly-aways: frizz of `amplitude` on a random `fraction` of the strands.
struct Strays {
    static constexpr OpRow kRow{StyleOpType::Strays,
                                "strays",
                                {{"fraction", 0.05},
                                 {"amplitude", 0.5},
                                 {"frequency", 1.0},
                                 {"octaves", 3.0},
                                 {"lacunarity", 2.0},
                                 {"gain", 0.5}},
                                kNeedsFrame,
                                DefaultRamp::FadeIn};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        addStrandNoise<kHash, false, true>(s, in);
    }
};

// The tangent turns towards D = cos(angle) N + sin(angle) B by theta = 2 pi turns a(t): each
// segment of the styled polyline is rotated about the axis T x D at its first point by the
// mean theta of its ends, and the segments are chained from the root. Lengths are kept; a
// straight strand with the default ramp becomes a circular arc whose tip has turned `turns`.
struct Bend {
    static constexpr OpRow kRow{StyleOpType::Bend,
                                "bend",
                                {{"turns", 0.25}, {"angle", 0.0}},
                                kNeedsFrame,
                                DefaultRamp::Linear};
    template <HashMode kHash>
    HAIRMESH_KERNEL static void apply(StrandState& s, const OpInput& in)
    {
        double* const* v = s.v;
        const std::size_t n = s.n;
        const double* const a = v[Work::kA];
        double* const X = v[Work::kX];
        double* const sn = v[Work::kU];
        double* const cs = v[Work::kV];
        const double psi = in.op.angle * (kTwoPi / 360.0);
        const double cp = std::cos(psi), sp = std::sin(psi);
        const double half = 0.5 * kTwoPi * in.op.turns;
        for (std::size_t j = 1; j < n; ++j) X[j] = half * (a[j - 1] + a[j]);
        kernels::sinCosArray(X + 1, n - 1, 1.0, 0.0, sn + 1, cs + 1);
        Vec3 from = load3(v, Work::kPx, 0), to = from;
        for (std::size_t j = 1; j < n; ++j) {
            const Vec3 p = load3(v, Work::kPx, j);
            const Vec3 d = p - from;
            from = p;
            const Vec3 axis = cp * load3(v, Work::kQx, j - 1) - sp * load3(v, Work::kNx, j - 1);
            to += cs[j] * d + sn[j] * glm::cross(axis, d) +
                  (1.0 - cs[j]) * glm::dot(axis, d) * axis;  // Rodrigues' rotation of d
            store3(v, Work::kPx, j, to);
        }
    }
};

template <class... Ops>
struct OpList {};

// The table, in StyleOpType order.
using Operations = OpList<Curl, Wave, Frizz, Noise, Clump, Length, Twist, Strays, Bend>;

}  // namespace ops

// Run the kernel of type on one strand: one direct, inlined call per row of the table.
template <kernels::HashMode kHash, class... Ops>
HAIRMESH_KERNEL void applyOperation(ops::OpList<Ops...>, StyleOpType type, StrandState& s,
                                    const OpInput& in)
{
    (void)((type == Ops::kRow.type && (Ops::template apply<kHash>(s, in), true)) || ...);
}

}  // namespace internal
}  // namespace hairmesh
