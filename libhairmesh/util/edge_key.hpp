// SPDX-License-Identifier: Apache-2.0
// 64-bit keys for pairs of 32-bit ids, for hash sets and sorted arrays of edges.
#pragma once

#include <cstdint>
#include <utility>

namespace hairmesh {
namespace internal {

// The ordered pair (a, b): a in the high word, b in the low one.
inline uint64_t pairKey(int32_t a, int32_t b)
{
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// The unordered pair {a, b}, e.g. an edge whichever way a face walks it.
inline uint64_t edgeKey(int32_t a, int32_t b)
{
    if (a > b) std::swap(a, b);
    return pairKey(a, b);
}

} // namespace internal
} // namespace hairmesh
