// SPDX-License-Identifier: Apache-2.0
// Plugin SDK: the one atomic file write of libhairmesh and its plugins (the library's .hmesh and
// .hair writers use it too). Header-only, POSIX, exception-free; part of hairmesh::plugin_sdk.
//
// The rules (docs/plugins.md):
// - only a regular file, or a path that does not exist yet, is replaced: a FIFO, a device, a
//   directory, a socket or a symbolic link at the path is refused before anything is written,
//   and checked again just before the rename;
// - the data go to a temporary in the target's directory, <target>.tmp.<pid>.<random>, created
//   exclusively (mode 0644);
// - commit() fsyncs the temporary, renames it over the target and then fsyncs the directory, so
//   readers see the old file or the new one, never a torn one;
// - on any failure, and when the writer goes without commit(), the temporary is removed and the
//   target is left as it was.
#ifndef HAIRMESH_SDK_ATOMIC_WRITE_HPP
#define HAIRMESH_SDK_ATOMIC_WRITE_HPP

#include <cerrno>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#if defined(__GNUC__) || defined(__clang__)
#  define HM_SDK_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#  define HM_SDK_PRINTF(f, a)
#endif

namespace hairmesh {
namespace sdk {

// An empty string when path may be replaced (a regular file or nothing), else why not.
inline std::string checkReplaceable(const std::string& path)
{
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return {};
        return path + ": cannot inspect it: " + std::strerror(errno);
    }
    if (S_ISREG(st.st_mode)) return {};
    const char* kind = S_ISFIFO(st.st_mode)  ? "a FIFO"
                       : S_ISCHR(st.st_mode) ? "a character device"
                       : S_ISBLK(st.st_mode) ? "a block device"
                       : S_ISDIR(st.st_mode) ? "a directory"
                       : S_ISLNK(st.st_mode) ? "a symbolic link"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    return path + ": refusing to replace it: it is " + kind + ", not a regular file";
}

// Writes one file atomically by the rules above. Every call returns false on failure, error()
// then says why ("<path>: ..."); after a failure the writer only accepts abandon().
class AtomicWriter {
public:
    AtomicWriter() = default;
    ~AtomicWriter() { abandon(); }
    AtomicWriter(const AtomicWriter&) = delete;
    AtomicWriter& operator=(const AtomicWriter&) = delete;

    // Creates the temporary beside path after checking that path may be replaced.
    bool open(const std::string& path)
    {
        abandon();
        mPath = path;
        mError.clear();
        std::string why = checkReplaceable(path);
        if (!why.empty()) return refuse(why);
        std::string name = path + ".tmp." + std::to_string(long(::getpid())) + ".XXXXXX";
        std::vector<char> buf(name.begin(), name.end());
        buf.push_back('\0');
        mFd = ::mkstemp(buf.data());
        if (mFd < 0) return fail("cannot create a temporary file beside it");
        mTemp = buf.data();
        ::fchmod(mFd, 0644);
        return true;
    }

    bool write(const void* data, std::size_t size)
    {
        if (mFd < 0) return refuse(mPath + ": not open for writing");
        const char* p = static_cast<const char*>(data);
        while (size > 0) {
            ssize_t n = ::write(mFd, p, size);
            if (n < 0) {
                if (errno == EINTR) continue;
                return fail("write failed");
            }
            p += n;
            size -= std::size_t(n);
        }
        return true;
    }

    // fsync, close, the second check, rename over the target, fsync of the directory.
    bool commit()
    {
        if (mFd < 0) return refuse(mPath + ": not open for writing");
        if (::fsync(mFd) != 0) return fail("fsync failed");
        int fd = mFd;
        mFd = -1;
        if (::close(fd) != 0) return fail("close failed");
        std::string why = checkReplaceable(mPath);
        if (!why.empty()) return refuse(why);
        if (::rename(mTemp.c_str(), mPath.c_str()) != 0) return fail("cannot replace the file");
        mTemp.clear();
        syncDirectory();
        return true;
    }

    // Closes and removes the temporary, if any; the target is untouched.
    void abandon()
    {
        if (mFd >= 0) ::close(mFd);
        mFd = -1;
        if (!mTemp.empty()) ::unlink(mTemp.c_str());
        mTemp.clear();
    }

    const std::string& error() const { return mError; }
    const std::string& path() const { return mPath; }

private:
    bool fail(const char* what)
    {
        std::string e = std::strerror(errno);
        return refuse(mPath + ": " + what + ": " + e);
    }
    bool refuse(const std::string& why)
    {
        abandon();
        mError = why;
        return false;
    }
    // Makes the rename itself durable; a file system that cannot sync a directory is no error.
    void syncDirectory() const
    {
        std::string dir = ".";
        std::size_t slash = mPath.find_last_of('/');
        if (slash != std::string::npos) dir = slash == 0 ? "/" : mPath.substr(0, slash);
        int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
        if (dfd >= 0) {
            ::fsync(dfd);
            ::close(dfd);
        }
    }

    std::string mPath, mTemp, mError;
    int mFd = -1;
};

// Text for an AtomicWriter, formatted with printf and handed over in large blocks; the first
// failure is kept (failed()) and later output is dropped.
class TextWriter {
public:
    explicit TextWriter(AtomicWriter& file, std::size_t blockSize = std::size_t(1) << 20)
        : mFile(file), mBuf(blockSize > 0 ? blockSize : 1)
    {
    }
    TextWriter(const TextWriter&) = delete;
    TextWriter& operator=(const TextWriter&) = delete;

    void printf(const char* format, ...) HM_SDK_PRINTF(2, 3)
    {
        va_list ap, again;
        va_start(ap, format);
        va_copy(again, ap);
        std::size_t room = mBuf.size() - mUsed;
        int n = std::vsnprintf(mBuf.data() + mUsed, room, format, ap);
        va_end(ap);
        if (n < 0) {
            mFailed = true;
        } else if (std::size_t(n) < room) {
            mUsed += std::size_t(n);
        } else if (flush()) {
            // It did not fit behind what was there: again at the front, in a larger block when
            // one block is too small for it.
            if (std::size_t(n) >= mBuf.size()) mBuf.resize(std::size_t(n) + 1);
            std::vsnprintf(mBuf.data(), mBuf.size(), format, again);
            mUsed = std::size_t(n);
        }
        va_end(again);
    }

    // Hands the buffered text to the file; false once anything failed.
    bool flush()
    {
        if (!mFailed && mUsed > 0 && !mFile.write(mBuf.data(), mUsed)) mFailed = true;
        mUsed = 0;
        return !mFailed;
    }
    bool failed() const { return mFailed; }
    // Why it failed: the file's error, or a formatting failure of printf.
    std::string error() const
    {
        if (!mFile.error().empty()) return mFile.error();
        return mFailed ? mFile.path() + ": formatting the text failed" : std::string();
    }

private:
    AtomicWriter& mFile;
    std::vector<char> mBuf;
    std::size_t mUsed = 0;
    bool mFailed = false;
};

} // namespace sdk
} // namespace hairmesh

#endif // HAIRMESH_SDK_ATOMIC_WRITE_HPP
