#include "vdb/sandboxed_read.h"

#include <fcntl.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace zeta {

namespace {

/// The child's exit status when @a read gave a reason (sent on the pipe); 0 is a clean read.
/// Why not 1: a sanitizer's report exits with 1, and that is a crash.
constexpr int kChildRefused = 86;

#if defined(__x86_64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_X86_64;
#elif defined(__aarch64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_AARCH64;
#else
constexpr std::uint32_t kAuditArch = 0;
#endif

/// @brief Make every mmap or mremap over @a maxBytes fail with ENOMEM in this process, and
/// every brk fail. Why brk too: glibc's malloc grows its main heap with brk, whose argument
/// is an address, not a size; refused, malloc takes its memory from mmap, where the cap holds.
/// Why brk "returns 0" rather than an errno: the kernel's brk reports failure by returning an
/// address below the one asked for, and glibc reads its result as that address.
/// @return false where no filter could be installed (the read then runs uncapped).
bool
capMappings(std::uint32_t maxBytes)
{
    if (kAuditArch == 0) return false;
    // Offsets of a 64-bit argument's halves (little-endian) in seccomp_data.
    constexpr std::uint32_t kArgs = offsetof(seccomp_data, args);
    constexpr std::uint32_t kMmapLength = kArgs + 1 * 8, kMremapNewSize = kArgs + 2 * 8;
    // Instruction numbers of the jump targets; BPF jumps count from the next instruction.
    enum : std::uint8_t { kMmap = 6, kMremap = 10, kAllow = 14, kDeny = 15, kBrk = 16 };
    auto to = [](std::uint8_t target, std::uint8_t from) { return std::uint8_t(target - from - 1); };
    sock_filter program[] = {
        /* 0 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
        /* 1 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, kAuditArch, 0, to(kAllow, 1)),
        /* 2 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
        /* 3 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_brk, to(kBrk, 3), 0),
        /* 4 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_mmap, to(kMmap, 4), 0),
        /* 5 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_mremap, to(kMremap, 5), to(kAllow, 5)),
        /* 6 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kMmapLength + 4),
        /* 7 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, 0, 0, to(kDeny, 7)),
        /* 8 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kMmapLength),
        /* 9 */ BPF_JUMP(BPF_JMP | BPF_JGT | BPF_K, maxBytes, to(kDeny, 9), to(kAllow, 9)),
        /* 10 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kMremapNewSize + 4),
        /* 11 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, 0, 0, to(kDeny, 11)),
        /* 12 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kMremapNewSize),
        /* 13 */ BPF_JUMP(BPF_JMP | BPF_JGT | BPF_K, maxBytes, to(kDeny, 13), to(kAllow, 13)),
        /* 14 */ BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        /* 15 */ BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (ENOMEM & SECCOMP_RET_DATA)),
        /* 16 */ BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | 0),
    };
    sock_fprog filter{static_cast<unsigned short>(sizeof(program) / sizeof(program[0])), program};
    return ::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) == 0 &&
           ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &filter, 0, 0) == 0;
}

/// Write all of @a size bytes at @a data to @a fd (a pipe or socket); false if it closed.
/// Why send with MSG_NOSIGNAL on sockets: a peer gone must be an answer, not a SIGPIPE.
bool
writeAll(int fd, const void* data, std::size_t size, bool socket)
{
    const char* bytes = static_cast<const char*>(data);
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = socket ? ::send(fd, bytes + done, size - done, MSG_NOSIGNAL)
                                 : ::write(fd, bytes + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += std::size_t(n);
    }
    return true;
}

/// Read exactly @a size bytes from @a fd into @a data; false if it closed first.
bool
readExactly(int fd, void* data, std::size_t size)
{
    char* bytes = static_cast<char*>(data);
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::read(fd, bytes + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += std::size_t(n);
    }
    return true;
}

/// Everything the other end writes to @a fd until it closes it.
std::string
readAll(int fd)
{
    std::string text;
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof(buffer));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return text;
        text.append(buffer, std::size_t(n));
    }
}

/// A string on the socket: its length, then its bytes.
bool
sendText(int fd, const std::string& text)
{
    const std::uint32_t length = std::uint32_t(text.size());
    return writeAll(fd, &length, sizeof(length), true) && writeAll(fd, text.data(), text.size(), true);
}

/// The longest string either end accepts: a path or a one-line reason. Why a bound: a
/// length read from a socket is still a length to allocate.
constexpr std::uint32_t kMaxMessage = 1u << 20;

bool
receiveText(int fd, std::string& text)
{
    std::uint32_t length = 0;
    if (!readExactly(fd, &length, sizeof(length)) || length > kMaxMessage) return false;
    text.resize(length);
    return readExactly(fd, text.data(), length);
}

/// A message of @a size bytes at @a data with room for one descriptor beside it.
struct FdMessage {
    iovec io;
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
    msghdr msg{};

    FdMessage(void* data, std::size_t size) : io{data, size}
    {
        msg.msg_iov = &io;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof(control);
    }
    FdMessage(const FdMessage&) = delete;
    FdMessage& operator=(const FdMessage&) = delete;
};

/// @brief Send @a size bytes at @a data with the descriptor @a fd attached (none if -1).
bool
sendWithFd(int channel, const void* data, std::size_t size, int fd)
{
    if (fd < 0) return writeAll(channel, data, size, true);
    FdMessage m(const_cast<void*>(data), size);
    cmsghdr* c = CMSG_FIRSTHDR(&m.msg);
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_RIGHTS;
    c->cmsg_len = CMSG_LEN(sizeof(int));
    std::memcpy(CMSG_DATA(c), &fd, sizeof(int));
    ssize_t n;
    do {
        n = ::sendmsg(channel, &m.msg, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    return std::size_t(n) == size || writeAll(channel, static_cast<const char*>(data) + n, size - std::size_t(n), true);
}

/// @brief Read exactly @a size bytes into @a data, and the descriptor sent with them into
/// @a fd (left as it is if none came).
bool
receiveWithFd(int channel, void* data, std::size_t size, OwnedFd& fd)
{
    FdMessage m(data, size);
    ssize_t n;
    do {
        n = ::recvmsg(channel, &m.msg, MSG_CMSG_CLOEXEC);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg); c; c = CMSG_NXTHDR(&m.msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS && c->cmsg_len == CMSG_LEN(sizeof(int))) {
            int received = -1;
            std::memcpy(&received, CMSG_DATA(c), sizeof(int));
            fd = OwnedFd(received);
        }
    }
    return std::size_t(n) == size || readExactly(channel, static_cast<char*>(data) + n, size - std::size_t(n));
}

/// How a child's read ended, as the reader process tells it.
struct Verdict {
    std::int32_t signal = 0;  ///< the signal that killed the child, or 0
    std::int32_t status = 0;  ///< its exit status otherwise
};

/// @brief Fork a child that runs @a read on @a path with its mappings capped; wait for it.
/// @param callerChannel the reader process's socket to its caller, which the child closes.
/// @param reason receives what the child wrote (its Read's message).
/// @param handOver the memory file the child may write to (-1 if none).
Verdict
readInChild(const std::string& path, ReadPurpose purpose, const SandboxedReader::Read& read, int callerChannel,
            int handOver, std::string& reason)
{
    int channel[2];
    // No child to be had: a clean verdict, so the caller reads in-process, unsandboxed.
    if (::pipe2(channel, O_CLOEXEC) != 0) return {};
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(channel[0]);
        ::close(channel[1]);
        return {};
    }
    if (pid == 0) {
        ::close(channel[0]);
        ::close(callerChannel);
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        // The child dies of its own signal: a host's crash handlers (a DCC's crash reporter,
        // libFuzzer's) would otherwise report the reader's crash as one of their process.
        for (const int fatal : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) ::signal(fatal, SIG_DFL);
        capMappings(std::uint32_t(kMaxSandboxedMapping));
        std::string text;
        try {
            text = read(path, purpose, handOver);
        } catch (...) {
            text = path + ": not a readable VDB file (its reader failed)";
        }
        writeAll(channel[1], text.data(), text.size(), false);
        ::_exit(text.empty() ? 0 : kChildRefused);
    }
    ::close(channel[1]);
    reason = readAll(channel[0]);
    ::close(channel[0]);
    if (reason.size() > kMaxMessage) reason.resize(kMaxMessage);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status)) return {WTERMSIG(status), 0};
    return {0, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

/// @brief The reader process: one path in, one child forked, its verdict out, until the
/// caller closes @a channel.
[[noreturn]] void
serve(int channel, pid_t caller, const SandboxedReader::Read& read)
{
    // Killed with the caller's thread; if the caller is already gone, so is the work.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != caller) ::_exit(0);
    for (const int interrupt : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(interrupt, SIG_IGN);
    // The crash's report (glibc writes to the terminal unless told otherwise) is not the
    // user's concern: the caller says what happened in one line. Standard streams closed
    // here also keep a pipe on the caller's stdout from waiting on this process to end.
    ::setenv("LIBC_FATAL_STDERR_", "1", 1);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
        for (const int stream : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) ::dup2(null, stream);
        if (null > STDERR_FILENO) ::close(null);
    }
    std::string path, reason;
    for (;;) {
        ReadPurpose purpose{};
        if (!readExactly(channel, &purpose, sizeof(purpose)) || purpose > ReadPurpose::Description ||
            !receiveText(channel, path)) {
            ::_exit(0);
        }
        reason.clear();
        // Why a memory file made here, not in the child: the child's mappings are capped,
        // and the file must outlive it.
        OwnedFd handOver(::memfd_create("zeta-hand-over", MFD_CLOEXEC));
        const Verdict verdict = readInChild(path, purpose, read, channel, handOver.get(), reason);
        const int attached = verdict.signal == 0 && verdict.status == 0 ? handOver.get() : -1;
        if (!sendWithFd(channel, &verdict, sizeof(verdict), attached) || !sendText(channel, reason)) ::_exit(0);
    }
}

/// The one line the caller gets for @a verdict on @a path, "" for a clean read.
std::string
describe(const std::string& path, const Verdict& verdict, const std::string& reason)
{
    if (verdict.signal != 0) {
        return path + ": not a readable VDB file (damaged: OpenVDB's reader crashed on it, signal " +
               std::to_string(verdict.signal) + ")";
    }
    if (verdict.status == kChildRefused && !reason.empty()) return reason;
    if (verdict.status != 0) {
        return path + ": not a readable VDB file (damaged: OpenVDB's reader failed on it, exit status " +
               std::to_string(verdict.status) + ")";
    }
    return "";
}

} // namespace

SandboxedReader::SandboxedReader(Read read)
{
    int channel[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, channel) != 0) return;
    const pid_t caller = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(channel[0]);
        ::close(channel[1]);
        return;
    }
    if (pid == 0) {
        ::close(channel[0]);
        serve(channel[1], caller, read);
    }
    ::close(channel[1]);
    mChannel = channel[0];
    mServer = pid;
}

SandboxedReader::~SandboxedReader()
{
    if (mServer < 0) return;
    if (mChannel >= 0) ::close(mChannel);
    // Why kill, not wait for it to see the closed socket: it may be waiting on a child's
    // long read, and closing must not wait for that.
    ::kill(mServer, SIGKILL);
    while (::waitpid(mServer, nullptr, 0) < 0 && errno == EINTR) {
    }
}

bool
SandboxedReader::running() const
{
    std::lock_guard<std::mutex> lock(mMutex);
    return mChannel >= 0;
}

OwnedFd&
OwnedFd::operator=(OwnedFd&& o) noexcept
{
    if (this != &o) {
        if (mFd >= 0) ::close(mFd);
        mFd = o.mFd;
        o.mFd = -1;
    }
    return *this;
}

OwnedFd::~OwnedFd()
{
    if (mFd >= 0) ::close(mFd);
}

std::string
SandboxedReader::read(const std::string& path, OwnedFd* handOver, ReadPurpose purpose)
{
    std::lock_guard<std::mutex> lock(mMutex);
    if (mChannel < 0) return "";
    Verdict verdict;
    std::string reason;
    OwnedFd written;
    if (!writeAll(mChannel, &purpose, sizeof(purpose), true) || !sendText(mChannel, path) ||
        !receiveWithFd(mChannel, &verdict, sizeof(verdict), written) || !receiveText(mChannel, reason)) {
        // The reader process is gone (killed from outside): reads go on unsandboxed.
        ::close(mChannel);
        mChannel = -1;
        return "";
    }
    const std::string refused = describe(path, verdict, reason);
    if (refused.empty() && handOver) *handOver = std::move(written);
    return refused;
}

} // namespace zeta
