// Huge-page advice for the large arrays of a subdivision level (memory.hpp).
#include "subdiv/memory.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hairmesh {
namespace internal {
namespace subdiv {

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

void adviseHugePages(const void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes < kHugePage) return;
    const std::uintptr_t begin = std::uintptr_t(data) & ~(kHugePage - 1);
    const std::uintptr_t end = (std::uintptr_t(data) + bytes + kHugePage - 1) & ~(kHugePage - 1);
    advise(begin, end, MADV_HUGEPAGE);
#if defined(MADV_COLLAPSE)
    const int collapse = MADV_COLLAPSE;
#else
    const int collapse = 25; // Linux 6.1; older kernels answer EINVAL
#endif
    advise(begin, begin + kHugePage, collapse);
    if (end - begin > kHugePage) advise(end - kHugePage, end, collapse);
#else
    (void)data;
    (void)bytes;
#endif
}

void* allocateLarge(std::size_t bytes)
{
    void* p = nullptr;
    if (bytes >= kHugePage) {
        const std::size_t rounded = (bytes + kHugePage - 1) & ~(kHugePage - 1);
        p = std::aligned_alloc(kHugePage, rounded);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        if (p) advise(std::uintptr_t(p), std::uintptr_t(p) + rounded, MADV_HUGEPAGE);
#endif
    } else {
        p = std::malloc(bytes ? bytes : 1);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
