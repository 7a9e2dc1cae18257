#include "io/atomic_file.hpp"

#include <hairmesh/common.hpp>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hairmesh {
namespace internal {

static std::string errnoText() { return std::strerror(errno); }

AtomicFile::AtomicFile(const std::string& path) : mPath(path)
{
    mTemp = path + ".tmp.XXXXXX";
    std::vector<char> buf(mTemp.begin(), mTemp.end());
    buf.push_back('\0');
    mFd = ::mkstemp(buf.data());
    if (mFd < 0) throw Error(ErrorCode::Io, path + ": cannot create a temporary file beside it: " + errnoText());
    mTemp = buf.data();
    ::fchmod(mFd, 0644);
}

AtomicFile::~AtomicFile()
{
    if (mFd >= 0) {
        ::close(mFd);
        ::unlink(mTemp.c_str());
    }
}

void AtomicFile::write(const void* data, std::size_t size)
{
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        ssize_t n = ::write(mFd, p, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Error(ErrorCode::Io, mPath + ": write failed: " + errnoText());
        }
        p += n;
        size -= std::size_t(n);
    }
}

void AtomicFile::commit()
{
    if (::fsync(mFd) != 0) throw Error(ErrorCode::Io, mPath + ": fsync failed: " + errnoText());
    if (::close(mFd) != 0) { mFd = -1; ::unlink(mTemp.c_str()); throw Error(ErrorCode::Io, mPath + ": close failed: " + errnoText()); }
    mFd = -1;
    if (::rename(mTemp.c_str(), mPath.c_str()) != 0) {
        std::string e = errnoText();
        ::unlink(mTemp.c_str());
        throw Error(ErrorCode::Io, mPath + ": cannot replace the file: " + e);
    }
    // Make the rename itself durable.
    std::string dir = ".";
    auto slash = mPath.find_last_of('/');
    if (slash != std::string::npos) dir = slash == 0 ? "/" : mPath.substr(0, slash);
    int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (dfd >= 0) { ::fsync(dfd); ::close(dfd); }
}

std::vector<unsigned char> readFile(const std::string& path, std::size_t maxBytes)
{
    int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw Error(ErrorCode::Io, path + ": cannot open: " + errnoText());
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw Error(ErrorCode::Io, path + ": not a regular file");
    }
    if (std::size_t(st.st_size) > maxBytes) {
        ::close(fd);
        throw Error(ErrorCode::Io, path + ": the file is " + std::to_string(st.st_size) + " bytes, more than the " +
                    std::to_string(maxBytes) + " this reader accepts");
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
