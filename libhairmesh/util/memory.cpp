// SPDX-License-Identifier: Apache-2.0
// Huge-page advice for large arrays written once (memory.hpp).
#include "util/memory.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdint>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hairmesh {
namespace internal {

namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t(1) << 21;

#if defined(__linux__) && defined(MADV_HUGEPAGE)
void advise(std::uintptr_t begin, std::uintptr_t end, int advice)
{
    // Errors are ignored: advice the kernel does not know, or a range partly outside the
    // mapping, only leaves those pages small.
    (void)madvise(reinterpret_cast<void*>(begin), end - begin, advice);
}
#endif

} // namespace

void adviseHugePages(std::initializer_list<Extent> arrays)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ranges;
    for (const Extent& a : arrays)
        if (a.bytes > 0)
            ranges.push_back({std::uintptr_t(a.data), std::uintptr_t(a.data) + a.bytes});
    std::sort(ranges.begin(), ranges.end());
    for (std::size_t i = 0; i < ranges.size();) {
        std::uintptr_t begin = ranges[i].first, end = ranges[i].second;
        for (++i; i < ranges.size() && ranges[i].first <= end + kHugePage; ++i)
            end = std::max(end, ranges[i].second);
        begin = (begin + kHugePage - 1) & ~(kHugePage - 1);
        end &= ~(kHugePage - 1);
        if (end > begin) advise(begin, end, MADV_HUGEPAGE);
    }
#else
    (void)arrays;
#endif
}

const char* hugePageMode()
{
    static const char* const mode = [] {
        const char* m = "unknown";
        if (FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r")) {
            char line[128] = {};
            if (std::fgets(line, sizeof line, f)) {
                // The mode in use is the bracketed one: "always [madvise] never".
                if (std::strstr(line, "[always]")) m = "always";
                else if (std::strstr(line, "[madvise]")) m = "madvise";
                else if (std::strstr(line, "[never]")) m = "never";
            }
            std::fclose(f);
        }
        return m;
    }();
    return mode;
}

} // namespace internal
} // namespace hairmesh
