// Large arrays of one subdivision level: written once, read a few times, tens of MB each. Most
// of their cost is the kernel faulting fresh pages in (on the Zen 2 KVM machine of
// docs/benchmarks.md about 0.8 ms per MB with 4 KiB pages, 0.12 ms with 2 MiB pages), so they
// ask for transparent huge pages before their first touch.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

// Asks for huge pages over [data, data + bytes) before it is first written: marks the 2 MiB
// pages it overlaps (the hint changes no contents) and collapses the first and last of them,
// which the allocator's bookkeeping has already touched and would otherwise keep on 4 KiB
// pages. Best effort: no effect where the kernel lacks either advice.
void adviseHugePages(const void* data, std::size_t bytes);

// Reserves room for n elements of an output array about to be written once, on huge pages.
template <class T> void reserveLarge(std::vector<T>& v, std::size_t n)
{
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(T));
}

// Sizes v to n elements on huge pages (zero-filled, which also faults the pages in) and
// returns its data for writing.
template <class T> T* sizeLarge(std::vector<T>& v, std::size_t n)
{
    reserveLarge(v, n);
    v.resize(n);
    return v.data();
}

// Memory of the level's own temporaries: 2 MiB aligned (so every whole huge page of it is its
// own), not zero-filled.
void* allocateLarge(std::size_t bytes);
struct LargeFree {
    void operator()(void* p) const { std::free(p); }
};

// An internal array that is written before it is read: no zero-filling, an inlined append.
template <class T> struct Buffer {
    std::unique_ptr<T[], LargeFree> data;
    std::size_t count = 0, capacity = 0;
    void reserve(std::size_t n)
    {
        if (n <= capacity) return;
        std::unique_ptr<T[], LargeFree> grown(static_cast<T*>(allocateLarge(n * sizeof(T))));
        std::copy(data.get(), data.get() + count, grown.get());
        data = std::move(grown);
        capacity = n;
    }
    void push(T v)
    {
        if (count == capacity) reserve(std::max<std::size_t>(1024, 2 * capacity));
        data[count++] = v;
    }
    std::size_t size() const { return count; }
    T operator[](std::size_t i) const { return data[i]; }
};

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
