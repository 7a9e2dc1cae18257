// SPDX-License-Identifier: Apache-2.0
// Thread count of the library's parallel work (results never depend on it) and the memory
// budget of one operation.
#pragma once

#include <hairmesh/common.hpp>

#include <string>

namespace hairmesh {

// Limit the worker threads of every later call (0 restores the default: all cores).
HAIRMESH_API void setMaxThreads(int count);
// The current limit (the number of cores when unlimited).
HAIRMESH_API int maxThreads();

// Operations that can be asked for too much (grow, wisps, cylinders, hair groups, subdivision,
// extrusions) estimate their output before allocating it and refuse an estimate over the
// budget with Error(OutOfMemory) "grow: 2147483647 strands would need 37.2 GB, more than the
// memory budget of 15.6 GB", never a raw std::bad_alloc. The default budget is the physical
// memory, or the address-space / data-segment rlimit where lower.
HAIRMESH_API uint64_t memoryBudget();
// Sets the budget for every later call (0: the default again).
HAIRMESH_API void setMemoryBudget(uint64_t bytes);
// Throws the error above when bytes is over the budget; what names the request.
HAIRMESH_API void checkMemory(double bytes, const std::string& what);
// "37.2 GB" (decimal units, three significant digits).
HAIRMESH_API std::string formatBytes(double bytes);

} // namespace hairmesh
