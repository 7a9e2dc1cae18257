// SPDX-License-Identifier: Apache-2.0
// Counter-based random numbers: a value depends only on (seed, stream, index), never on which
// thread asks or in what order, which makes every sampler deterministic for any thread count.
#pragma once

#include <cstdint>

namespace hairmesh {
namespace internal {

inline uint64_t mix64(uint64_t z)
{
    // splitmix64 finaliser
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

inline uint64_t hash3(uint64_t seed, uint64_t stream, uint64_t index)
{
    return mix64(mix64(mix64(seed) ^ (stream * 0xd1b54a32d192ed03ull)) ^ index);
}

// Uniform in [0, 1) with 53 random bits.
inline double uniform01(uint64_t seed, uint64_t stream, uint64_t index)
{
    return double(hash3(seed, stream, index) >> 11) * (1.0 / 9007199254740992.0);
}

} // namespace internal
} // namespace hairmesh
