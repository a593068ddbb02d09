/// @file launcher.cpp
/// @brief The `zeta` command: it runs the command line proper (`libexec/zeta/zeta-cli`, next
/// to it in the build tree, one level up where installed) with glibc's malloc told to back its
/// heap with transparent huge pages (the tunable glibc.malloc.hugetlb=1) and to grow each heap
/// 32 MiB at a time (glibc.malloc.top_pad), unless the caller's GLIBC_TUNABLES already says
/// what a tunable is.
///
/// Why huge pages: a grid is millions of leaf buffers of 2 KiB, each allocated by OpenVDB
/// on its own; on 4 KiB pages every one costs the kernel a page fault, and on a virtual
/// machine a fault costs microseconds. Measured on this project's 2-core VM: `zeta info` of
/// the 241 MB cloud 2.75 s -> 1.30-1.69 s, its 1920x1080 render 4.59 s -> 3.23 s, smoke1's
/// 640x480 render 0.32 s -> 0.26 s (whole processes, same images).
/// Why the padding: a heap grown a few pages at a time never holds an aligned 2 MiB range, so
/// the kernel cannot give it a huge page, and the leaves read from a file fault 4 KiB at a
/// time; grown 32 MiB at a time it can. Only touched pages count as memory. Measured on smoke1
/// (`--model vdb_render`, 640x480): the reader child's and the hand-over's page faults 1,700 ->
/// 500, zeta's load 45 -> 30 ms.
/// Why a launcher: glibc reads its tunables from the environment once, when a process
/// starts, so they must be set before the renderer's process exists; this program links
/// only libc and costs about a millisecond, where the renderer re-running itself would pay
/// its dynamic loading (50 ms) twice.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

/// The tunables set where the caller's environment does not set them.
constexpr const char* kTunables[] = {"glibc.malloc.hugetlb=1", "glibc.malloc.top_pad=33554432"};

/// Whether the tunables list @a tunables ("name=value:name=value") sets @a name.
bool
setsTunable(const std::string& tunables, const std::string& name)
{
    std::size_t at = 0;
    while (at <= tunables.size()) {
        const std::size_t end = std::min(tunables.find(':', at), tunables.size());
        if (tunables.compare(at, name.size() + 1, name + "=") == 0) return true;
        at = end + 1;
    }
    return false;
}

/// The folder of this executable, "" if the kernel does not say.
std::string
ownFolder()
{
    char path[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", path, sizeof(path) - 1);
    if (n <= 0) return "";
    const std::string self(path, std::size_t(n));
    return self.substr(0, self.rfind('/'));
}

} // namespace

int
main(int, char** argv)
{
    const char* given = std::getenv("GLIBC_TUNABLES");
    std::string tunables = given ? given : "";
    for (const std::string tunable : kTunables) {
        if (setsTunable(tunables, tunable.substr(0, tunable.find('=')))) continue;
        if (!tunables.empty()) tunables += ':';
        tunables += tunable;
    }
    ::setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    const std::string folder = ownFolder();
    const std::string candidates[] = {folder + "/libexec/zeta/zeta-cli", folder + "/../libexec/zeta/zeta-cli"};
    // The first that exists runs in this process's place; a failure past "not there" is final.
    const std::string* failed = &candidates[0];
    int error = ENOENT;
    for (const std::string& cli : candidates) {
        ::execv(cli.c_str(), argv);
        if (errno != ENOENT) {
            failed = &cli;
            error = errno;
            break;
        }
    }
    std::fprintf(stderr, "zeta: error: cannot run %s: %s\n", failed->c_str(), std::strerror(error));
    return 127;
}
