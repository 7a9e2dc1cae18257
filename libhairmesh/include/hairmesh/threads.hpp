// SPDX-License-Identifier: Apache-2.0
// Thread count of the library's parallel work. Results never depend on it.
#pragma once

#include <hairmesh/common.hpp>

namespace hairmesh {

// Limit the worker threads of every later call (0 restores the default: all cores).
HAIRMESH_API void setMaxThreads(int count);
// The current limit (the number of cores when unlimited).
HAIRMESH_API int maxThreads();

} // namespace hairmesh
