#include "vdb/sandboxed_read.h"

#include <fcntl.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstddef>
#include <cstdint>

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

/// Write all of @a text to @a fd (a pipe), as far as it will take it.
void
writeAll(int fd, const std::string& text)
{
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;
        done += std::size_t(n);
    }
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

} // namespace

std::string
readInChild(const std::string& path, const std::function<std::string()>& read)
{
    int channel[2];
    if (::pipe2(channel, O_CLOEXEC) != 0) return "";
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(channel[0]);
        ::close(channel[1]);
        return "";
    }
    if (pid == 0) {
        ::close(channel[0]);
        // The crash's report (glibc writes to the terminal unless told otherwise) is not
        // the user's concern: the parent says what happened in one line.
        ::setenv("LIBC_FATAL_STDERR_", "1", 1);
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, STDERR_FILENO);
        // The child dies of its own signal: a host's crash handlers (a DCC's crash reporter,
        // libFuzzer's) would otherwise report the reader's crash as one of their process.
        for (const int fatal : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) ::signal(fatal, SIG_DFL);
        capMappings(std::uint32_t(kMaxSandboxedMapping));
        std::string reason;
        try {
            reason = read();
        } catch (...) {
            reason = path + ": not a readable VDB file (its reader failed)";
        }
        writeAll(channel[1], reason);
        ::_exit(reason.empty() ? 0 : kChildRefused);
    }
    ::close(channel[1]);
    const std::string reason = readAll(channel[0]);
    ::close(channel[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status)) {
        return path + ": not a readable VDB file (damaged: OpenVDB's reader crashed on it, signal " +
               std::to_string(WTERMSIG(status)) + ")";
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == kChildRefused && !reason.empty()) return reason;
    if (code != 0) {
        return path + ": not a readable VDB file (damaged: OpenVDB's reader failed on it, exit status " +
               std::to_string(code) + ")";
    }
    return "";
}

} // namespace zeta
