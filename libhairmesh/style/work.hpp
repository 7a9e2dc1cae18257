// SPDX-License-Identifier: Apache-2.0
// The state the styling kernels (operations.hpp) share while one strand is styled: the
// per-thread structure-of-arrays buffers, the centre curves of clump and twist, and the
// random streams of a style.
#pragma once

#include "style/kernels.hpp"
#include "style/style_internal.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <memory>
#include <vector>

namespace hairmesh {
namespace internal {

// Random streams of the style (one per use).
enum StyleStream : uint64_t {
    kOpSeed = 101,
    kRadius = 1,
    kFrequency = 2,
    kPhase = 3,
    kAngle = 4,
    kNoiseSeed = 5,
    kCut = 6,
    kStray = 7,
    kLeader = 8,
    kBundleNoise = 9
};

// Curves a clump or twist pulls towards / turns around, and which one each strand uses.
struct Centres {
    Strands curves;
    std::vector<int32_t> ofStrand;  // per strand; -1: none
};

// Per-thread buffers for one strand, structure of arrays (see kernels.hpp).
struct Work {
    enum Array {
        kBx, kBy, kBz,  // the unstyled points
        kPx, kPy, kPz,  // the styled points
        kTx, kTy, kTz, kNx, kNy, kNz, kQx, kQy, kQz,  // the frame T, N, B
        kS, kT, kA,                                   // arc length, s / length, ramp
        kU, kV, kW, kX, kCx, kCy, kCz, kSeg,          // scratch, centre curve, segments
        kArrays
    };
    std::vector<double> store;
    std::size_t cap = 0;
    double* v[kArrays] = {};
    std::vector<Vec3> base;  // for the scalar frame
    StrandFrame frame;
    void reserve(std::size_t n)
    {
        if (n <= cap) return;
        cap = (n + 7) / 8 * 8;
        store.assign(std::size_t(kArrays) * cap, 0.0);
        for (int k = 0; k < kArrays; ++k) v[k] = store.data() + std::size_t(k) * cap;
    }
};

inline Vec3 load3(double* const* v, int k, std::size_t j)
{
    return Vec3(v[k][j], v[k + 1][j], v[k + 2][j]);
}
inline void store3(double* const* v, int k, std::size_t j, const Vec3& p)
{
    v[k][j] = p.x;
    v[k + 1][j] = p.y;
    v[k + 2][j] = p.z;
}

// Fill cx, cy, cz with the centre curve samples (interpolated at the cut tip) for strand i.
inline bool loadCentre(double* cx, double* cy, double* cz, const Centres& c, std::size_t i,
                       std::size_t n, double tipIndex)
{
    const int32_t k = c.ofStrand[i];
    if (k < 0) return false;
    const Strands& L = c.curves;
    const float* q = L.points.data() + 3 * L.offsets[std::size_t(k)];
    const std::size_t m = std::size_t(L.offsets[std::size_t(k) + 1] - L.offsets[std::size_t(k)]);
    for (std::size_t j = 0; j + 1 < n; ++j) {
        cx[j] = q[3 * j];
        cy[j] = q[3 * j + 1];
        cz[j] = q[3 * j + 2];
    }
    // The tip: at its base index (fractional after a cut).
    const std::size_t j0 = std::min(m - 1, std::size_t(tipIndex));
    const std::size_t j1 = std::min(m - 1, j0 + 1);
    const double u = tipIndex - double(j0);
    const Vec3 a(q[3 * j0], q[3 * j0 + 1], q[3 * j0 + 2]),
        b(q[3 * j1], q[3 * j1 + 1], q[3 * j1 + 2]);
    const Vec3 tip = a + u * (b - a);
    cx[n - 1] = tip.x;
    cy[n - 1] = tip.y;
    cz[n - 1] = tip.z;
    return true;
}

// One strand while its operations run: the work arrays and what a kernel may change.
struct StrandState {
    double* const* v;    // Work::v: unstyled and styled points, frame, s, t, ramp, scratch
    std::size_t index;   // the strand's index (random streams, centre curves)
    int32_t bundle;
    std::size_t n;       // point count; a cut lowers it
    double tipIndex;     // base index of the (possibly cut) tip
    bool haveFrame;      // T, N, B hold the frame (an operation with kNeedsFrame ran)
    float* widths;       // the strand's output widths (a cut interpolates the tip's)
};

// What one operation reads for one strand: a(t) = weight * ramp(t) is in v[Work::kA].
struct OpInput {
    const StyleOp& op;
    uint64_t seed;          // the operation's seed (style seed, index, op seed)
    double weight;          // amount * mask weight, not 0
    const Centres* centres; // kUsesCentres operations
};

}  // namespace internal
}  // namespace hairmesh
