/// @file launcher_cli_test.cpp
/// @brief The `zeta` launcher (src/cli/launcher.cpp): it runs the command line proper with
/// its arguments, adds glibc's huge-page and heap-padding tunables to the caller's tunables and
/// keeps a choice the caller made; without the command line it says so in one line.

#include "support/cli_runner.h"
#include "support/test_volumes.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace zeta::test {
namespace launcher_cli_test {

/// A copy of the launcher in a folder of this test's own (tests run side by side), beside a
/// stand-in for the command line that prints its environment's tunables and its arguments.
struct LauncherCopy {
    std::string folder = scratchFolder();
    std::string launcher = folder + "/zeta";

    explicit LauncherCopy(bool withCommandLine)
    {
        std::filesystem::create_directories(folder + "/libexec/zeta");
        std::filesystem::copy_file(ZETA_EXE, launcher);
        if (!withCommandLine) return;
        const std::string cli = folder + "/libexec/zeta/zeta-cli";
        std::ofstream(cli) << "#!/bin/sh\necho \"tunables=${GLIBC_TUNABLES-unset} args=$*\"\n";
        ::chmod(cli.c_str(), 0755);
    }
    ~LauncherCopy() { std::filesystem::remove_all(folder); }
};

TEST(Launcher, RunsTheCommandLineWithHugePagesAndTheArguments)
{
    const LauncherCopy copy(true);
    const RunResult r = runProgram("/usr/bin/env", {"-u", "GLIBC_TUNABLES", copy.launcher, "info", "a b.vdb"});
    expectSuccess(r);
    EXPECT_EQ(r.out, "tunables=glibc.malloc.hugetlb=1:glibc.malloc.top_pad=33554432 args=info a b.vdb\n") << r;
}

TEST(Launcher, AddsHugePagesToTheCallersTunables)
{
    const LauncherCopy copy(true);
    const RunResult r = runProgram("/usr/bin/env", {"GLIBC_TUNABLES=glibc.malloc.check=3", copy.launcher, "--version"});
    expectSuccess(r);
    EXPECT_EQ(r.out, "tunables=glibc.malloc.check=3:glibc.malloc.hugetlb=1:glibc.malloc.top_pad=33554432 args=--version\n")
        << r;
}

TEST(Launcher, KeepsTheCallersChoiceOfHugePagesAndPadding)
{
    const LauncherCopy copy(true);
    const std::pair<std::string, std::string> cases[] = {
        {"glibc.malloc.hugetlb=0", "glibc.malloc.hugetlb=0:glibc.malloc.top_pad=33554432"},
        {"glibc.malloc.check=3:glibc.malloc.hugetlb=0", "glibc.malloc.check=3:glibc.malloc.hugetlb=0:glibc.malloc.top_pad=33554432"},
        {"glibc.malloc.top_pad=0", "glibc.malloc.top_pad=0:glibc.malloc.hugetlb=1"},
        {"glibc.malloc.top_pad=0:glibc.malloc.hugetlb=0", "glibc.malloc.top_pad=0:glibc.malloc.hugetlb=0"},
    };
    for (const auto& [given, passed] : cases) {
        const RunResult r = runProgram("/usr/bin/env", {"GLIBC_TUNABLES=" + given, copy.launcher, "info"});
        expectSuccess(r);
        EXPECT_EQ(r.out, "tunables=" + passed + " args=info\n") << r;
    }
}

TEST(Launcher, WithoutTheCommandLineSaysSoInOneLine)
{
    const LauncherCopy copy(false);
    const RunResult r = runProgram(copy.launcher, {"--version"});
    EXPECT_EQ(r.exitCode, 127) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_EQ(r.err, "zeta: error: cannot run " + copy.folder + "/libexec/zeta/zeta-cli: No such file or directory\n") << r;
}

} // namespace launcher_cli_test
} // namespace zeta::test
