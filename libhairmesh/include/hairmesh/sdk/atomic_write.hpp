// SPDX-License-Identifier: Apache-2.0
// Plugin SDK: the one atomic file write of libhairmesh and its plugins (the library's .hmesh and
// .hair writers use it too). Header-only, POSIX, exception-free; part of hairmesh::plugin_sdk.
//
// The rules (docs/reliability.md, "Safe outputs and limits"):
// - only a regular file, or a path that does not exist yet, is replaced: a FIFO, a device, a
//   directory or a socket at the path is refused before anything is written, and checked again
//   just before the rename;
// - a symbolic link to a regular file is written through: the file it points to is replaced and
//   the link is kept; a link to nothing or to a special file is refused;
// - the data go to a temporary in the (final) target's directory,
//   <target>.tmp.<pid>.<6 random characters>, created exclusively (mode 0644);
// - commit() fsyncs the temporary, renames it over the target and then fsyncs the directory, so
//   readers see the old file or the new one, never a torn one;
// - on any failure, and when the writer goes without commit(), the temporary is removed and the
//   target is left as it was; SIGINT and SIGTERM remove the open temporaries before the process
//   ends, where the signal's action is the default one when a writer opens (a host's own
//   handler is left alone: that process may go on and finish its save);
// - the stale rule: open() removes from the target's directory every temporary of that name
//   pattern whose writer pid is not alive and that was last written more than
//   kStaleTemporarySeconds ago (a writer killed by SIGKILL or a power cut leaves one).
#ifndef HAIRMESH_SDK_ATOMIC_WRITE_HPP
#define HAIRMESH_SDK_ATOMIC_WRITE_HPP

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>
#include <string>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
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

// A temporary whose writer is gone is removed by the next save into its folder once it has not
// been written for this long (10 minutes: far longer than any pause inside a save, so a writer
// whose pid this process cannot see, in another pid namespace, is not cut off).
constexpr long kStaleTemporarySeconds = 600;

namespace detail {

// Temporaries being written, for the signal handler: fixed storage, so the handler needs no
// allocation. state: 0 free, 1 being filled, 2 registered. A path too long for a slot, or a
// 33rd open writer, goes unregistered and is left to the stale rule.
struct TempSlot {
    std::atomic<int> state;
    char path[PATH_MAX];
};
constexpr int kTempSlots = 32;

inline TempSlot* tempSlots()
{
    static TempSlot slots[kTempSlots]; // zero-initialised, no guard: safe in a handler
    return slots;
}

inline struct sigaction* previousActions()
{
    static struct sigaction previous[2]; // SIGINT, SIGTERM
    return previous;
}

// Async-signal-safe: unlink() the registered temporaries, then hand the signal on to the
// cleaner installed before this one (another copy of this header, e.g. in a plugin) or, at the
// end of the chain, deliver it with the default action (SA_RESETHAND restored it) once the
// handler returns.
inline void removeTemporariesOnSignal(int sig, siginfo_t* info, void* context)
{
    int saved = errno;
    TempSlot* slots = tempSlots();
    for (int i = 0; i < kTempSlots; ++i)
        if (slots[i].state.load(std::memory_order_acquire) == 2) ::unlink(slots[i].path);
    const struct sigaction& prev = previousActions()[sig == SIGINT ? 0 : 1];
    if ((prev.sa_flags & SA_SIGINFO) && prev.sa_sigaction) prev.sa_sigaction(sig, info, context);
    else ::raise(sig);
    errno = saved;
}

// A cleaner (ours or another copy's) is a one-shot SA_SIGINFO handler; anything else the host
// installed (a handler that lets the program go on, SIG_IGN) is left alone, so that a save is
// never cut short in a process that survives the signal.
inline bool isCleaner(const struct sigaction& a)
{
    return (a.sa_flags & SA_SIGINFO) && (a.sa_flags & SA_RESETHAND) && a.sa_sigaction;
}

// Checked at every open(), so a handler the host reset to the default later is covered again
// (and a forked child starts from its own state).
inline void installSignalCleaner()
{
    static std::mutex lock;
    std::lock_guard<std::mutex> guard(lock);
    const int signals[2] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; ++k) {
        struct sigaction current;
        if (::sigaction(signals[k], nullptr, &current) != 0) continue;
        if ((current.sa_flags & SA_SIGINFO) && current.sa_sigaction == removeTemporariesOnSignal)
            continue;
        if (current.sa_handler != SIG_DFL && !isCleaner(current)) continue;
        previousActions()[k] = current;
        struct sigaction mine;
        std::memset(&mine, 0, sizeof mine);
        mine.sa_sigaction = removeTemporariesOnSignal;
        mine.sa_flags = SA_SIGINFO | SA_RESETHAND;
        sigfillset(&mine.sa_mask);
        ::sigaction(signals[k], &mine, nullptr);
    }
}

inline int registerTemporary(const std::string& path)
{
    if (path.size() >= PATH_MAX) return -1;
    TempSlot* slots = tempSlots();
    for (int i = 0; i < kTempSlots; ++i) {
        int expected = 0;
        if (!slots[i].state.compare_exchange_strong(expected, 1)) continue;
        std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
        slots[i].state.store(2, std::memory_order_release);
        return i;
    }
    return -1;
}

inline void unregisterTemporary(int slot)
{
    if (slot >= 0) tempSlots()[slot].state.store(0, std::memory_order_release);
}

// The writer pid of a temporary's name "<anything>.tmp.<pid>.<6 characters>", or -1.
inline long temporaryPid(const char* name)
{
    std::size_t n = std::strlen(name);
    if (n < 13) return -1;
    const char* suffix = name + n - 7; // ".XXXXXX"
    if (*suffix != '.') return -1;
    for (const char* c = suffix + 1; *c; ++c)
        if (!((*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z')))
            return -1;
    const char* digits = suffix;
    while (digits > name && digits[-1] >= '0' && digits[-1] <= '9') --digits;
    if (digits == suffix || suffix - digits > 10) return -1;
    if (digits - name < 6 || std::strncmp(digits - 5, ".tmp.", 5) != 0) return -1;
    return std::strtol(digits, nullptr, 10);
}

inline std::string directoryOf(const std::string& path)
{
    std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

} // namespace detail

// Removes the stale temporaries of dir by the rule above: the name pattern, a regular file of
// this user, its writer pid not alive (kill(pid, 0) gives ESRCH; a pid of another user counts
// as alive) and not written for more than maxAgeSeconds. Returns how many it removed.
inline int removeStaleTemporaries(const std::string& dir,
                                  long maxAgeSeconds = kStaleTemporarySeconds)
{
    DIR* d = ::opendir(dir.c_str());
    if (!d) return 0;
    int removed = 0;
    const std::time_t now = std::time(nullptr);
    while (dirent* e = ::readdir(d)) {
        long pid = detail::temporaryPid(e->d_name);
        if (pid <= 0 || pid == long(::getpid())) continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
        std::string path = dir + "/" + e->d_name;
        struct stat st;
        if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
        if (st.st_uid != ::geteuid() || now - st.st_mtime <= maxAgeSeconds) continue;
        if (::unlink(path.c_str()) == 0) ++removed;
    }
    ::closedir(d);
    return removed;
}

// An empty string when path may be replaced (a regular file, a symbolic link to one, or
// nothing), else why not.
inline std::string checkReplaceable(const std::string& path)
{
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return {};
        return path + ": cannot inspect it: " + std::strerror(errno);
    }
    if (S_ISREG(st.st_mode)) return {};
    if (S_ISLNK(st.st_mode)) {
        struct stat target;
        if (::stat(path.c_str(), &target) != 0)
            return path + ": refusing to write through it: it is a symbolic link to nothing (" +
                   std::strerror(errno) + ")";
        if (S_ISREG(target.st_mode)) return {};
        return path + ": refusing to write through it: it is a symbolic link to something that "
                      "is not a regular file";
    }
    const char* kind = S_ISFIFO(st.st_mode)  ? "a FIFO"
                       : S_ISCHR(st.st_mode) ? "a character device"
                       : S_ISBLK(st.st_mode) ? "a block device"
                       : S_ISDIR(st.st_mode) ? "a directory"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    return path + ": refusing to replace it: it is " + kind + ", not a regular file";
}

// An empty string when output is none of the inputs (compared by device and inode, so a hard
// link, a symbolic link or another spelling of an input is found too), else why not. Inputs
// that do not exist are skipped.
inline std::string checkNotInput(const std::string& output, const std::vector<std::string>& inputs)
{
    struct stat out;
    if (::stat(output.c_str(), &out) != 0) return {};
    for (const std::string& input : inputs) {
        struct stat in;
        if (::stat(input.c_str(), &in) != 0) continue;
        if (in.st_dev == out.st_dev && in.st_ino == out.st_ino)
            return output + ": refusing to overwrite an input (it is the same file as " + input +
                   ")";
    }
    return {};
}

// Writes one file atomically by the rules above. Every call returns false on failure, error()
// then says why ("<path>: ..."); after a failure the writer only accepts abandon().
class AtomicWriter {
public:
    AtomicWriter() = default;
    ~AtomicWriter() { abandon(); }
    AtomicWriter(const AtomicWriter&) = delete;
    AtomicWriter& operator=(const AtomicWriter&) = delete;

    // Creates the temporary beside path (beside the file a symbolic link points to) after
    // checking that path may be replaced and removing the folder's stale temporaries.
    bool open(const std::string& path)
    {
        abandon();
        mPath = path;
        mTarget = path;
        mError.clear();
        std::string why = checkReplaceable(path);
        if (!why.empty()) return refuse(why);
        struct stat st;
        if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
            char* resolved = ::realpath(path.c_str(), nullptr);
            if (!resolved) return fail("cannot resolve the symbolic link");
            mTarget = resolved;
            std::free(resolved);
        }
        removeStaleTemporaries(detail::directoryOf(mTarget));
        detail::installSignalCleaner();
        std::string name = mTarget + ".tmp." + std::to_string(long(::getpid())) + ".XXXXXX";
        std::vector<char> buf(name.begin(), name.end());
        buf.push_back('\0');
        mFd = ::mkostemp(buf.data(), O_CLOEXEC);
        if (mFd < 0) return fail("cannot create a temporary file beside it");
        mTemp = buf.data();
        mSlot = detail::registerTemporary(mTemp);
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
        std::string why = checkReplaceable(mTarget);
        if (!why.empty()) return refuse(why);
        if (::rename(mTemp.c_str(), mTarget.c_str()) != 0) return fail("cannot replace the file");
        detail::unregisterTemporary(mSlot);
        mSlot = -1;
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
        detail::unregisterTemporary(mSlot);
        mSlot = -1;
        mTemp.clear();
    }

    const std::string& error() const { return mError; }
    const std::string& path() const { return mPath; }
    // The file replaced: path, or the regular file a symbolic link at path points to.
    const std::string& target() const { return mTarget; }
    // The temporary being written (empty when none).
    const std::string& temporary() const { return mTemp; }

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
        int dfd = ::open(detail::directoryOf(mTarget).c_str(), O_RDONLY | O_DIRECTORY);
        if (dfd >= 0) {
            ::fsync(dfd);
            ::close(dfd);
        }
    }

    std::string mPath, mTarget, mTemp, mError;
    int mFd = -1;
    int mSlot = -1;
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
