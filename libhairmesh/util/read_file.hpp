// SPDX-License-Identifier: Apache-2.0
// The one reader of whole input files: a regular file only (not a directory, FIFO or device,
// which could be endless), its size checked against the caller's limit before anything is
// allocated. Errors are Error(Io) naming the path.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace hairmesh {
namespace internal {

std::vector<unsigned char> readFile(const std::string& path, std::size_t maxBytes);

} // namespace internal
} // namespace hairmesh
