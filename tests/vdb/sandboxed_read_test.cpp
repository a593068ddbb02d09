/// @file sandboxed_read_test.cpp
/// @brief SandboxedReader: a clean read, a reason sent back, a crash, the mapping cap that
/// makes a damaged length fail at once instead of being allocated and zeroed, and reads made
/// while other threads hold locks (the reason the children come from a process of their own).

#include "vdb/sandboxed_read.h"

#include "support/time_scale.h"

#include <unistd.h>

#include <openvdb/openvdb.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace zeta {
namespace sandboxed_read_test {

// Whether ASan's allocator serves this test: gcc says so with a macro, clang with a feature.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
constexpr bool kAddressSanitizer = __has_feature(address_sanitizer);
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(SandboxedRead, ACleanReadGivesNoReason)
{
    SandboxedReader reader([](const std::string&, ReadPurpose, int) { return std::string(); });
    ASSERT_TRUE(reader.running());
    EXPECT_EQ(reader.read("f.vdb"), "");
}

TEST(SandboxedRead, WhatTheChildWritesComesBackInItsMemoryFile)
{
    SandboxedReader reader([](const std::string& path, ReadPurpose, int handOver) {
        const std::string text = "grids of " + path;
        return ::write(handOver, text.data(), text.size()) == ssize_t(text.size()) ? std::string() : "no write";
    });
    for (const char* path : {"f.vdb", "g.vdb"}) {
        OwnedFd handOver;
        ASSERT_EQ(reader.read(path, &handOver), "");
        ASSERT_TRUE(handOver) << path;
        char text[64] = {};
        const ssize_t n = ::pread(handOver.get(), text, sizeof(text) - 1, 0);
        EXPECT_EQ(std::string(text, std::size_t(std::max<ssize_t>(n, 0))), std::string("grids of ") + path);
    }
}

TEST(SandboxedRead, TheChildIsToldWhatToWrite)
{
    SandboxedReader reader([](const std::string&, ReadPurpose purpose, int handOver) {
        const std::string text = purpose == ReadPurpose::Description ? "description" : "grids";
        return ::write(handOver, text.data(), text.size()) == ssize_t(text.size()) ? std::string() : "no write";
    });
    for (const ReadPurpose purpose : {ReadPurpose::Description, ReadPurpose::Grids, ReadPurpose::Description}) {
        OwnedFd handOver;
        ASSERT_EQ(reader.read("f.vdb", &handOver, purpose), "");
        char text[64] = {};
        const ssize_t n = ::pread(handOver.get(), text, sizeof(text) - 1, 0);
        EXPECT_EQ(std::string(text, std::size_t(std::max<ssize_t>(n, 0))),
                  purpose == ReadPurpose::Description ? "description" : "grids");
    }
}

TEST(SandboxedRead, ARefusedReadHandsNothingOver)
{
    SandboxedReader reader([](const std::string& path, ReadPurpose, int handOver) {
        (void)::write(handOver, "partial", 7);
        return path + ": not a readable VDB file (damaged)";
    });
    OwnedFd handOver;
    EXPECT_EQ(reader.read("f.vdb", &handOver), "f.vdb: not a readable VDB file (damaged)");
    EXPECT_FALSE(handOver);
}

TEST(SandboxedRead, TheChildsReasonComesBackWhole)
{
    SandboxedReader reader(
        [](const std::string& path, ReadPurpose, int) { return path + ": not a readable VDB file (it ends before its data does)"; });
    EXPECT_EQ(reader.read("f.vdb"), "f.vdb: not a readable VDB file (it ends before its data does)");
    EXPECT_EQ(reader.read("g.vdb"), "g.vdb: not a readable VDB file (it ends before its data does)");
}

TEST(SandboxedRead, ACrashInTheChildIsARefusalNamingTheFileAndSignal)
{
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string {
        std::raise(SIGSEGV);
        return "";
    });
    const std::string reason = reader.read("f.vdb");
    EXPECT_NE(reason.find("f.vdb: "), std::string::npos) << reason;
    EXPECT_NE(reason.find("crashed"), std::string::npos) << reason;
    EXPECT_NE(reason.find("signal 11"), std::string::npos) << reason;
    // The reader process itself lives on: the next file gets its own child.
    EXPECT_TRUE(reader.running());
    EXPECT_NE(reader.read("g.vdb").find("g.vdb: "), std::string::npos);
}

TEST(SandboxedRead, AnEscapingExceptionIsARefusal)
{
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string { throw std::runtime_error("x"); });
    const std::string reason = reader.read("f.vdb");
    EXPECT_NE(reason.find("f.vdb: "), std::string::npos) << reason;
}

TEST(SandboxedRead, AnAllocationOverTheCapFailsAtOnce)
{
    // A damaged 3 GiB string length, as OpenVDB's readString would allocate and zero it.
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string {
        try {
            std::string claimed(std::size_t(3) << 30, ' ');
            return claimed.size() > 0 ? "allocated" : "";
        } catch (const std::bad_alloc&) {
            return "refused";
        }
    });
    const auto start = std::chrono::steady_clock::now();
    const std::string reason = reader.read("f.vdb");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (kAddressSanitizer) {
        EXPECT_NE(reason, "allocated");  // ASan's allocator dies of it instead of throwing
    } else {
        EXPECT_EQ(reason, "refused");
    }
    EXPECT_LT(seconds, 1.0 * test::kTimeScale);
}

TEST(SandboxedRead, ManySmallAllocationsAndOneUnderTheCapStillWork)
{
    // The heap grows by mmap once brk is refused: a real read's node allocations must work.
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string {
        std::vector<std::vector<float>> leaves;
        for (int n = 0; n < 100000; ++n) leaves.emplace_back(512, 1.0f);
        std::vector<char> chunk(kMaxSandboxedMapping / 2, 'x');
        return leaves.size() == 100000 && chunk.back() == 'x' ? "" : "lost";
    });
    EXPECT_EQ(reader.read("f.vdb"), "");
}

/// A lock that another thread of the caller holds while a file is read.
std::timed_mutex gHeldElsewhere;

TEST(SandboxedRead, ALockAnotherThreadHoldsDuringTheReadDoesNotReachTheChild)
{
    // A child forked from the caller would copy the lock as held, by a thread it does not
    // have, and wait for it: so did TBB's locks (a sequence's second frame hung).
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string {
        if (!gHeldElsewhere.try_lock_for(std::chrono::seconds(5))) return "the lock was copied as held";
        gHeldElsewhere.unlock();
        return "";
    });
    std::mutex m;
    std::condition_variable cv;
    bool held = false, done = false;
    std::thread holder([&] {
        std::lock_guard<std::timed_mutex> lock(gHeldElsewhere);
        std::unique_lock<std::mutex> state(m);
        held = true;
        cv.notify_all();
        cv.wait(state, [&] { return done; });
    });
    {
        std::unique_lock<std::mutex> state(m);
        cv.wait(state, [&] { return held; });
    }
    EXPECT_EQ(reader.read("f.vdb"), "");
    {
        std::lock_guard<std::mutex> state(m);
        done = true;
    }
    cv.notify_all();
    holder.join();
}

TEST(SandboxedRead, ReadsBetweenParallelRendersAllComplete)
{
    // The CLI's sequence: a render on TBB's workers, then the next frame's file, many times;
    // each read builds and frees an OpenVDB tree, which runs TBB in the child.
    openvdb::initialize();
    SandboxedReader reader([](const std::string&, ReadPurpose, int) -> std::string {
        openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
        auto acc = grid->getAccessor();
        for (int i = 0; i < 20000; ++i) acc.setValue(openvdb::Coord(i, i % 97, i % 13), 1.0f);
        return grid->activeVoxelCount() == 20000 ? "" : "lost voxels";
    });
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 8);
    for (int frame = 0; frame < 100; ++frame) {
        tbb::parallel_for(0, 2000, [](int i) {
            std::vector<float> scratch(512 * std::size_t(i % 7 + 1), 1.0f);
            (void)scratch;
        });
        ASSERT_EQ(reader.read("f.vdb"), "") << "frame " << frame;
    }
}

} // namespace sandboxed_read_test
} // namespace zeta
