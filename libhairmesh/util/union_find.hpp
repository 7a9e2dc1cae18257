// SPDX-License-Identifier: Apache-2.0
// Disjoint sets over the ids 0 .. n-1 (union-find with path halving). A set is represented by
// its lowest id, so the representatives depend only on which ids were joined, never on the
// order of the unions or finds: callers may read them as component labels.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace hairmesh {
namespace internal {

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : mParent(n) { std::iota(mParent.begin(), mParent.end(), 0); }

    // The lowest id in x's set.
    int32_t find(int32_t x)
    {
        while (mParent[x] != x) {
            mParent[x] = mParent[mParent[x]];
            x = mParent[x];
        }
        return x;
    }

    // Joins the sets of x and y; false when they were one set already.
    bool unite(int32_t x, int32_t y)
    {
        x = find(x);
        y = find(y);
        if (x == y) return false;
        mParent[std::max(x, y)] = std::min(x, y);
        return true;
    }

private:
    std::vector<int32_t> mParent;
};

} // namespace internal
} // namespace hairmesh
