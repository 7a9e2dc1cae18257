// SPDX-License-Identifier: Apache-2.0
// Members of wisps and cylinders: their random streams and how they spread across a
// cross-section (RadialDistribution).
#pragma once

#include "util/error.hpp"
#include <hairmesh/style.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace hairmesh {
namespace internal {

// Random streams of wisp and cylinder members (one per use).
enum MemberStream : uint64_t {
    kRho = 1,
    kPhi = 2,
    kWander = 3,
    kMemberCut = 4,
    kChildRho = 5,
    kChildPhi = 6
};

// Throws Error(InvalidArgument) for a value outside RadialDistribution.
inline void checkDistribution(RadialDistribution d, const char* what)
{
    const int v = int(d);
    if (v < 0 || v > 2)
        internal::throwError(ErrorCode::InvalidArgument, std::string(what),
                             ": unknown radial distribution ", v);
}

// Normalised distance from the centre (in [0, 1]) of a member, from a uniform u in [0, 1).
inline double radialSample(RadialDistribution d, double exponent, double u)
{
    switch (d) {
    case RadialDistribution::Uniform: return std::sqrt(u);
    case RadialDistribution::Gaussian:
        return std::min(1.0, 0.5 * std::sqrt(-2.0 * std::log1p(-u)));  // Rayleigh
    case RadialDistribution::Power: return std::pow(u, exponent);
    }
    return 0.0;
}

}  // namespace internal
}  // namespace hairmesh
