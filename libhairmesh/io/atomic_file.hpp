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

// The plugin SDK's atomic write (sdk/atomic_write.hpp: regular files or links to one only, a
// temporary beside the target named with the pid and a random suffix, removed on SIGINT and
// SIGTERM, stale ones of dead writers removed, fsync before the rename) with its failures
// thrown as Error(Io). Without commit() the temporary is removed.
class AtomicFile {
public:
    explicit AtomicFile(const std::string& path);
    void write(const void* data, std::size_t size);
    void commit();

private:
    sdk::AtomicWriter mWriter;
};

} // namespace internal
} // namespace hairmesh
