/// @file sandboxed_read_test.cpp
/// @brief readInChild: a clean read, a reason sent back, a crash, and the mapping cap that
/// makes a damaged length fail at once instead of being allocated and zeroed.

#include "vdb/sandboxed_read.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <new>
#include <string>
#include <vector>

namespace zeta {
namespace {

TEST(SandboxedRead, ACleanReadGivesNoReason)
{
    EXPECT_EQ(readInChild("f.vdb", [] { return std::string(); }), "");
}

TEST(SandboxedRead, TheChildsReasonComesBackWhole)
{
    const std::string reason = "f.vdb: not a readable VDB file (it ends before its data does)";
    EXPECT_EQ(readInChild("f.vdb", [&] { return reason; }), reason);
}

TEST(SandboxedRead, ACrashInTheChildIsARefusalNamingTheFileAndSignal)
{
    const std::string reason = readInChild("f.vdb", []() -> std::string {
        std::raise(SIGSEGV);
        return "";
    });
    EXPECT_NE(reason.find("f.vdb: "), std::string::npos) << reason;
    EXPECT_NE(reason.find("crashed"), std::string::npos) << reason;
    EXPECT_NE(reason.find("signal 11"), std::string::npos) << reason;
}

TEST(SandboxedRead, AnEscapingExceptionIsARefusal)
{
    const std::string reason = readInChild("f.vdb", []() -> std::string { throw std::runtime_error("x"); });
    EXPECT_NE(reason.find("f.vdb: "), std::string::npos) << reason;
}

TEST(SandboxedRead, AnAllocationOverTheCapFailsAtOnce)
{
    // A damaged 3 GiB string length, as OpenVDB's readString would allocate and zero it.
    const auto start = std::chrono::steady_clock::now();
    const std::string reason = readInChild("f.vdb", []() -> std::string {
        try {
            std::string claimed(std::size_t(3) << 30, ' ');
            return claimed.size() > 0 ? "allocated" : "";
        } catch (const std::bad_alloc&) {
            return "refused";
        }
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
#if defined(__SANITIZE_ADDRESS__)
    EXPECT_NE(reason, "allocated");  // ASan's allocator dies of it instead of throwing
#else
    EXPECT_EQ(reason, "refused");
#endif
    EXPECT_LT(seconds, 1.0);
}

TEST(SandboxedRead, ManySmallAllocationsAndOneUnderTheCapStillWork)
{
    // The heap grows by mmap once brk is refused: a real read's node allocations must work.
    const std::string reason = readInChild("f.vdb", []() -> std::string {
        std::vector<std::vector<float>> leaves;
        for (int n = 0; n < 100000; ++n) leaves.emplace_back(512, 1.0f);
        std::vector<char> chunk(kMaxSandboxedMapping / 2, 'x');
        return leaves.size() == 100000 && chunk.back() == 'x' ? "" : "lost";
    });
    EXPECT_EQ(reason, "");
}

} // namespace
} // namespace zeta
