// SPDX-License-Identifier: Apache-2.0
#include "util/read_file.hpp"
#include "util/error.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hairmesh {
namespace internal {

static std::string errnoText() { return std::strerror(errno); }

std::vector<unsigned char> readFile(const std::string& path, std::size_t maxBytes)
{
    // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat() refuses it (it does
    // not change reads of a regular file).
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw Error(ErrorCode::Io, path + ": cannot open: " + errnoText());
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw Error(ErrorCode::Io, path + ": not a regular file");
    }
    if (std::size_t(st.st_size) > maxBytes) {
        ::close(fd);
        internal::throwError(ErrorCode::Io, path, ": the file is ", st.st_size,
                             " bytes, more than the ", maxBytes, " this reader accepts");
    }
    std::vector<unsigned char> data(std::size_t(st.st_size));
    std::size_t got = 0;
    while (got < data.size()) {
        ssize_t n = ::read(fd, data.data() + got, data.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) { ::close(fd); throw Error(ErrorCode::Io, path + ": read failed"); }
        got += std::size_t(n);
    }
    ::close(fd);
    return data;
}

} // namespace internal
} // namespace hairmesh
