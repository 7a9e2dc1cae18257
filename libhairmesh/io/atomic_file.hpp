// Atomic file writes and bounded file reads shared by every format.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace hairmesh {
namespace internal {

// Writes go to a temporary file beside the target; commit() flushes, fsyncs and renames it over
// the target, so readers see the old file or the new one, never a torn one. Without commit()
// the temporary is removed.
class AtomicFile {
public:
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    void write(const void* data, std::size_t size);
    void commit();

private:
    std::string mPath, mTemp;
    int mFd = -1;
};

// The whole file, refusing files larger than maxBytes. Throws Error(Io).
std::vector<unsigned char> readFile(const std::string& path, std::size_t maxBytes);

} // namespace internal
} // namespace hairmesh
