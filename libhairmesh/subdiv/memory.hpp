// SPDX-License-Identifier: Apache-2.0
// Large arrays of one subdivision level get huge-page advice before their first touch: the
// helper lives in util/memory.hpp (strands use it too).
#pragma once

#include "util/memory.hpp"

namespace hairmesh {
namespace internal {
namespace subdiv {

using internal::Extent;
using internal::adviseHugePages;
using internal::extentOf;

} // namespace subdiv
} // namespace internal
} // namespace hairmesh
