// SPDX-License-Identifier: Apache-2.0
// Large arrays written once per call and read a few times (subdivision levels, strands): tens
// to hundreds of MB each. Most of their cost is the kernel faulting fresh pages in (on the Zen 2
// KVM machine of docs/benchmarks.md about 0.8 ms per MB with 4 KiB pages, 0.12 ms with 2 MiB
// pages), so they ask for transparent huge pages before their first touch.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <vector>

namespace hairmesh {
namespace internal {

// The storage of one array: its data and its capacity in bytes.
struct Extent {
    const void* data;
    std::size_t bytes;
};
template <class V> Extent extentOf(const V& v)
{
    return {v.data(), v.capacity() * sizeof(typename V::value_type)};
}

// Asks for huge pages over arrays just reserved together and not yet written: over each group
// of them that lie within 2 MiB of one another (the allocator's bookkeeping between them
// included; the hint changes no contents), the whole 2 MiB pages inside. Reserving them one
// after the other first matters: a 2 MiB page that the allocator has touched, or that runs past
// the end of its mapping, stays on 4 KiB pages. Best effort: no effect without the advice.
void adviseHugePages(std::initializer_list<Extent> arrays);

// The kernel's transparent huge page mode: "always", "madvise", "never" (from
// /sys/kernel/mm/transparent_hugepage/enabled), or "unknown" where it cannot be read.
const char* hugePageMode();

} // namespace internal
} // namespace hairmesh
