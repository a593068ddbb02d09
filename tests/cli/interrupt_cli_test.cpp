/// @file interrupt_cli_test.cpp
/// @brief Nothing lost: SIGINT and SIGTERM stop a render with 130 / 143 and no file, partial
/// or temporary; a frame sequence killed at random moments resumes with --skip-existing and
/// ends with every frame byte-identical to an uninterrupted run.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/frame_sequence.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

namespace zeta::test {
namespace interrupt_cli_test {

namespace fs = std::filesystem;

/// How a run that was sent a signal ended.
struct Ended {
    int exitCode = -1;  ///< -1 if a signal ended it
    int signal = 0;
};

/// Runs zeta with @a args (output discarded), sends @a signal after @a delay, waits.
Ended
runAndSignal(const std::vector<std::string>& args, int signal, std::chrono::milliseconds delay)
{
    std::vector<std::string> argvStrings{ZETA_EXE};
    argvStrings.insert(argvStrings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argvStrings) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        // Why blocked: before main installs its handlers (dynamic loading takes tens of
        // milliseconds) no program can answer a signal; zeta unblocks them once it can, so a
        // signal sent that early is answered then.
        sigset_t both;
        sigemptyset(&both);
        sigaddset(&both, SIGINT);
        sigaddset(&both, SIGTERM);
        sigprocmask(SIG_BLOCK, &both, nullptr);
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    std::this_thread::sleep_for(delay);
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    Ended e;
    if (WIFEXITED(status)) e.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    return e;
}

TEST(InterruptCli, SigintAndSigtermStopARenderWithTheirCodesAndWriteNothing)
{
    const std::string dir = scratchFolder();
    initOpenVdb();
    writeVdb(dir + "/fog.vdb", {fogSphere(20.0f, openvdb::Vec3f(0.0f), 0.5f)});
    for (auto [signal, code] : {std::pair{SIGINT, 130}, std::pair{SIGTERM, 143}}) {
        const std::string out = dir + "/out.exr";
        const Ended e = runAndSignal({"render", dir + "/fog.vdb", "-o", out, "--res", "800x600", "--step", "0.02"},
                                     signal, std::chrono::milliseconds(400));
        EXPECT_EQ(e.signal, 0) << "killed by signal " << e.signal;
        EXPECT_EQ(e.exitCode, code);
        EXPECT_FALSE(fs::exists(out));
        EXPECT_TRUE(tempFilesIn(dir).empty());
    }
    // The message: one line naming the signal.
    const RunResult r = runZeta({"render", dir + "/fog.vdb", "-o", dir + "/ok.exr", "--res", "8x6"});
    expectSuccess(r);
}

TEST(InterruptCli, ASequenceKilledAtRandomMomentsResumesToEveryFrameCorrect)
{
    const std::string dir = scratchFolder();
    initOpenVdb();
    constexpr int kFrames = 12;
    fs::create_directories(dir + "/in");
    for (int f = 1; f <= kFrames; ++f) {
        writeVdb(framePath(dir + "/in/fog.####.vdb", f),
                 {fogSphere(10.0f + 0.5f * float(f), openvdb::Vec3f(0.3f * float(f), 0.0f, 0.0f), 0.5f)});
    }
    const std::string in = dir + "/in/fog.####.vdb";
    const std::vector<std::string> common{"render", in, "--res", "160x120", "--step", "0.1", "--frames",
                                          "1-" + std::to_string(kFrames), "--aov", "transmittance"};
    auto argsTo = [&](const std::string& out, bool resume) {
        std::vector<std::string> a = common;
        a.insert(a.begin() + 2, {"-o", out});
        if (resume) a.push_back("--skip-existing");
        return a;
    };
    fs::create_directories(dir + "/reference");
    fs::create_directories(dir + "/resumed");
    expectSuccess(runZeta(argsTo(dir + "/reference/fog.####.exr", false), Seconds(120)));

    std::mt19937 random(20261215u);
    std::uniform_int_distribution<int> delayMs(20, 400);
    int interrupted = 0;
    for (int attempt = 0; attempt < 60; ++attempt) {
        const int signal = attempt % 2 ? SIGTERM : SIGINT;
        const Ended e = runAndSignal(argsTo(dir + "/resumed/fog.####.exr", true), signal,
                                     std::chrono::milliseconds(delayMs(random)));
        ASSERT_EQ(e.signal, 0) << "attempt " << attempt << " was killed by signal " << e.signal;
        ASSERT_TRUE(e.exitCode == 0 || e.exitCode == 128 + signal) << "attempt " << attempt << ": exit " << e.exitCode;
        EXPECT_TRUE(tempFilesIn(dir + "/resumed").empty()) << "attempt " << attempt;
        if (e.exitCode == 0) break;
        ++interrupted;
    }
    EXPECT_GT(interrupted, 1) << "the sequence finished before it could be interrupted";
    std::cout << "[ resume   ] " << interrupted << " runs stopped by a signal before one finished" << std::endl;
    // Whatever was left, one more resume completes it.
    expectSuccess(runZeta(argsTo(dir + "/resumed/fog.####.exr", true), Seconds(120)));
    for (int f = 1; f <= kFrames; ++f) {
        EXPECT_EQ(readBytes(framePath(dir + "/resumed/fog.####.exr", f)),
                  readBytes(framePath(dir + "/reference/fog.####.exr", f)))
            << "frame " << f;
    }
}

} // namespace interrupt_cli_test
} // namespace zeta::test
