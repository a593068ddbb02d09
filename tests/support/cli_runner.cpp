#include "support/cli_runner.h"
#include "support/time_scale.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

extern char** environ;

namespace zeta::test {

namespace fs = std::filesystem;

std::ostream&
operator<<(std::ostream& os, const RunResult& r)
{
    return os << "exit " << r.exitCode << ", signal " << r.signal << (r.timedOut ? " (timed out)" : "")
              << "\n--- stdout ---\n" << r.out << "--- stderr ---\n" << r.err << "--------------";
}

RunResult
runProgram(const std::string& exe, const std::vector<std::string>& args, Seconds timeout)
{
    std::vector<std::string> argvStrings{exe};
    argvStrings.insert(argvStrings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argvStrings) argv.push_back(a.data());
    argv.push_back(nullptr);

    RunResult result;
    int outPipe[2], errPipe[2];
    if (::pipe2(outPipe, O_CLOEXEC) != 0 || ::pipe2(errPipe, O_CLOEXEC) != 0) {
        ADD_FAILURE() << "pipe: " << std::strerror(errno);
        return result;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, outPipe[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, errPipe[1], STDERR_FILENO);
    pid_t pid = -1;
    const int spawned = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(outPipe[1]);
    ::close(errPipe[1]);
    if (spawned != 0) {
        ::close(outPipe[0]);
        ::close(errPipe[0]);
        ADD_FAILURE() << "posix_spawn " << argv[0] << ": " << std::strerror(spawned);
        return result;
    }

    // Drain both pipes together so a chatty child never blocks on a full pipe.
    const auto deadline = std::chrono::steady_clock::now() + timeout * kTimeScale;
    std::array<pollfd, 2> fds{pollfd{outPipe[0], POLLIN, 0}, pollfd{errPipe[0], POLLIN, 0}};
    std::array<std::string*, 2> sinks{&result.out, &result.err};
    int openPipes = 2;
    while (openPipes > 0) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            result.timedOut = true;
            ::kill(pid, SIGKILL);
            break;
        }
        if (::poll(fds.data(), fds.size(), int(left.count())) < 0 && errno != EINTR) break;
        for (std::size_t k = 0; k < fds.size(); ++k) {
            if (fds[k].fd < 0 || fds[k].revents == 0) continue;
            char buffer[4096];
            const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[k]->append(buffer, std::size_t(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[k].fd);
                fds[k].fd = -1;
                --openPipes;
            }
        }
    }
    for (auto& f : fds) {
        if (f.fd >= 0) ::close(f.fd);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (WIFEXITED(status)) result.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    return result;
}

RunResult
runZeta(const std::vector<std::string>& args, Seconds timeout)
{
    return runProgram(ZETA_EXE, args, timeout);
}

std::string
smokePath()
{
    // Appended, not added: GCC 12 warns falsely (-Wstringop-overread) on literal + literal.
    std::string path(ZETA_SHARED_ASSETS);
    path += "/smoke1.vdb";
    return path;
}

std::vector<char>
readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void
writeBytes(const std::string& path, const std::vector<char>& bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::vector<std::string>
listFolder(const std::string& folder)
{
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

bool
isTempFile(const std::string& name)
{
    return !name.empty() && name[0] == '.' && name.find("zeta-tmp") != std::string::npos;
}

std::vector<std::string>
tempFilesIn(const std::string& folder)
{
    std::vector<std::string> temps;
    for (const auto& n : listFolder(folder)) {
        if (isTempFile(n)) temps.push_back(n);
    }
    return temps;
}

bool
looksLikeCrash(const std::string& err)
{
    for (const char* sign : {"terminate", "Aborted", "Segmentation", "core dumped", "what():", "internal error"}) {
        if (err.find(sign) != std::string::npos) return true;
    }
    return false;
}

void
expectRefusal(const RunResult& r, const std::string& key)
{
    EXPECT_FALSE(r.timedOut) << r;
    EXPECT_EQ(r.signal, 0) << r;
    EXPECT_EQ(r.exitCode, kExitBadInput) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be one line\n" << r;
    EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r;
    EXPECT_NE(r.err.find("zeta: error: "), std::string::npos) << r;
    EXPECT_NE(r.err.find(key), std::string::npos) << "stderr does not name '" << key << "'\n" << r;
    EXPECT_FALSE(looksLikeCrash(r.err)) << r;
    EXPECT_EQ(r.out, "") << r;
}

void
expectSuccess(const RunResult& r)
{
    EXPECT_FALSE(r.timedOut) << r;
    EXPECT_EQ(r.signal, 0) << r;
    EXPECT_EQ(r.exitCode, 0) << r;
    EXPECT_FALSE(looksLikeCrash(r.err)) << r;
}

std::string
metadataValue(const Image& image, const std::string& key)
{
    for (const auto& [k, v] : image.metadata) {
        if (k == key) return v;
    }
    return "";
}

std::uint32_t
bigEndian32(const std::vector<char>& bytes, std::size_t at)
{
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | std::uint8_t(bytes[at + k]);
    return v;
}

void
expectPng(const std::string& path, int width, int height)
{
    const std::vector<char> bytes = readBytes(path);
    ASSERT_GT(bytes.size(), kPngHeightOffset + 4) << path;
    for (std::size_t k = 0; k < kPngSignature.size(); ++k) {
        EXPECT_EQ(std::uint8_t(bytes[k]), kPngSignature[k]) << path << " byte " << k;
    }
    EXPECT_EQ(bigEndian32(bytes, kPngWidthOffset), std::uint32_t(width));
    EXPECT_EQ(bigEndian32(bytes, kPngHeightOffset), std::uint32_t(height));
}

} // namespace zeta::test
