// SPDX-License-Identifier: Apache-2.0
#include <hairmesh/threads.hpp>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sys/resource.h>
#include <unistd.h>

namespace hairmesh {

static std::mutex gMutex;
static std::unique_ptr<tbb::global_control> gControl;

void setMaxThreads(int count)
{
    std::lock_guard<std::mutex> lock(gMutex);
    gControl.reset();
    if (count > 0)
        gControl = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, std::size_t(count));
}

int maxThreads()
{
    return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

static std::atomic<uint64_t> gMemoryBudget{0};

static uint64_t defaultMemoryBudget()
{
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    uint64_t budget = pages > 0 && size > 0 ? uint64_t(pages) * uint64_t(size) : UINT64_MAX;
    for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
        struct rlimit l;
        if (::getrlimit(resource, &l) == 0 && l.rlim_cur != RLIM_INFINITY)
            budget = std::min<uint64_t>(budget, uint64_t(l.rlim_cur));
    }
    return budget;
}

uint64_t memoryBudget()
{
    const uint64_t set = gMemoryBudget.load();
    return set ? set : defaultMemoryBudget();
}

void setMemoryBudget(uint64_t bytes) { gMemoryBudget.store(bytes); }

std::string formatBytes(double bytes)
{
    const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
    int u = 0;
    while (bytes >= 1000.0 && u < 6) {
        bytes /= 1000.0;
        ++u;
    }
    char buf[64];
    if (u == 0) std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
    else std::snprintf(buf, sizeof buf, "%.*f %s", bytes < 10 ? 2 : bytes < 100 ? 1 : 0, bytes,
                       units[u]);
    return buf;
}

void checkMemory(double bytes, const std::string& what)
{
    const uint64_t budget = memoryBudget();
    if (!(bytes <= double(budget)))
        throw Error(ErrorCode::OutOfMemory, what + " would need " + formatBytes(bytes) +
                                                ", more than the memory budget of " +
                                                formatBytes(double(budget)));
}

} // namespace hairmesh
