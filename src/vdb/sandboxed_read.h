#pragma once
/// @file sandboxed_read.h
/// @brief Running a file's read in a throwaway child process, so that a damaged file which
/// crashes or exhausts OpenVDB's reader is refused instead of taking zeta down; what the
/// child read comes back in a memory file.

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace zeta {

/// @brief The largest single memory mapping the sandboxed read may make, in bytes.
/// @details Why a cap: OpenVDB sizes strings and compressed chunks by what the file claims
/// before it reads them, so a damaged length (up to 4 GiB) is allocated and zeroed, which
/// takes seconds and gigabytes before the short read is noticed. No leaf buffer, node, chunk
/// or string of a sound file comes near this.
constexpr unsigned long long kMaxSandboxedMapping = 256ull << 20;

/// @brief A reader process, forked when this is made, that runs each read in a child of its
/// own and says how the child ended.
/// @details Why a process of its own instead of forking the caller at each read: a child
/// forked from a process with other threads holds a copy of every lock those threads held at
/// that moment, with nobody left to release it. TBB's scheduler and allocator keep such
/// locks, and OpenVDB runs TBB inside its reader (a tree's destructor is a parallel_for), so a
/// child forked after a render had started TBB's workers could wait on one forever. This
/// process is forked while the caller has one thread and never starts another, so every child
/// it forks starts from a state without other threads or held locks.
///
/// Make it while the process has one thread and before anything has used TBB (the CLI makes
/// it at startup), on a thread that lives as long as it is used: the reader process is killed
/// when that thread ends. It ignores SIGINT, SIGTERM and SIGHUP, so the caller alone decides
/// what an interrupt does; it and its children never touch the caller's standard streams.
/// @brief A file descriptor, closed with this.
class OwnedFd {
public:
    OwnedFd() = default;
    explicit OwnedFd(int fd) : mFd(fd) {}
    OwnedFd(OwnedFd&& o) noexcept : mFd(o.mFd) { o.mFd = -1; }
    OwnedFd& operator=(OwnedFd&& o) noexcept;
    OwnedFd(const OwnedFd&) = delete;
    OwnedFd& operator=(const OwnedFd&) = delete;
    ~OwnedFd();

    int get() const { return mFd; }
    explicit operator bool() const { return mFd >= 0; }

private:
    int mFd = -1;
};

/// What the caller wants of a file the child reads: the child writes it to the hand-over.
enum class ReadPurpose : std::uint8_t {
    Grids,        ///< the grids themselves, for the caller to render
    Description,  ///< only what `zeta info` says of them, so the caller never builds them
};

class SandboxedReader {
public:
    /// Reads @a path; returns "" on success or the one-line reason the file cannot be read
    /// (the message of the InputError the caller would throw). It may write what @a purpose
    /// asks for to @a handOver, an empty memory file (-1 where none could be made) the caller
    /// gets back. Runs in the child, so it may crash or run out of memory.
    using Read = std::function<std::string(const std::string& path, ReadPurpose purpose, int handOver)>;

    /// Fork the reader process, which keeps its own copy of @a read.
    explicit SandboxedReader(Read read);
    /// Close the reader process (and a child still reading).
    ~SandboxedReader();
    SandboxedReader(const SandboxedReader&) = delete;
    SandboxedReader& operator=(const SandboxedReader&) = delete;

    /// @brief Read @a path in a fresh child of the reader process; one read at a time (a
    /// second caller waits for the first).
    /// @return "" if the child read the file; otherwise the reason: the Read's own message,
    /// or a line naming @a path saying the reader crashed (a signal, a sanitizer's exit) or
    /// ran out of memory under the cap. The child maps at most kMaxSandboxedMapping at once
    /// (on Linux x86-64 and AArch64, by a seccomp filter; elsewhere without a cap).
    /// Also "" if there is no reader process (none could be forked, or it was killed): the
    /// caller then reads in-process, unsandboxed.
    /// @param handOver if given, receives the memory file the child wrote (after a clean
    ///        read; otherwise it is left closed).
    /// @param purpose what the child is to write there.
    std::string read(const std::string& path, OwnedFd* handOver = nullptr, ReadPurpose purpose = ReadPurpose::Grids);

    /// Whether the reader process runs (false after a failed fork or once it has gone).
    bool running() const;

private:
    mutable std::mutex mMutex;
    int mChannel = -1;  ///< our end of the socket pair to the reader process; -1 once gone
    pid_t mServer = -1;
};

} // namespace zeta
