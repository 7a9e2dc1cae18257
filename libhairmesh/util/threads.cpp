// SPDX-License-Identifier: Apache-2.0
#include <hairmesh/threads.hpp>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <memory>
#include <mutex>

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

} // namespace hairmesh
