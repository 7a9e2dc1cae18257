// SPDX-License-Identifier: Apache-2.0
// Atomic file writes and bounded file reads shared by every format.
#pragma once

#include "util/read_file.hpp"

#include <hairmesh/sdk/atomic_write.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace hairmesh {
namespace internal {

// The plugin SDK's atomic write (sdk/atomic_write.hpp: regular files only, a temporary beside
// the target named with the pid, fsync before the rename) with its failures thrown as
// Error(Io). Without commit() the temporary is removed.
class AtomicFile {
public:
    explicit AtomicFile(const std::string& path);
    void write(const void* data, std::size_t size);
    void commit();

private:
    sdk::AtomicWriter mWriter;
};

// The whole file, refusing files larger than maxBytes. Throws Error(Io).
} // namespace internal
} // namespace hairmesh
