/// @file pipeline_cli_test.cpp
/// @brief Frame sequences and farm tiles through the real executable: 24 generated frames
/// render with a line each, resume with --skip-existing to the same bytes, render as tiles
/// that `zeta merge` stitches bit-identically; the GNU parallel recipe and the Slurm array
/// script (its tasks run here as Slurm would run them) give the full renders' pixels.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/frame_sequence.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace zeta::test {
namespace pipeline_cli_test {

namespace fs = std::filesystem;

const std::string kRes = "40x30";
/// Sequences of many frames run longer than one render.
constexpr Seconds kSequenceTimeout{120};

/// Frames 1..n of a fog sphere drifting and growing, as dir/in/fog.####.vdb.
std::string
writeFrames(const std::string& dir, int n)
{
    initOpenVdb();
    fs::create_directories(dir + "/in");
    for (int f = 1; f <= n; ++f) {
        auto grid = fogSphere(4.0f + 0.2f * float(f), openvdb::Vec3f(0.5f * float(f), 0.2f * float(f), 0.0f), 0.5f);
        writeVdb(framePath(dir + "/in/fog.####.vdb", f), {grid});
    }
    return dir + "/in/fog.####.vdb";
}

int
countLines(const std::string& text, const std::string& key)
{
    std::istringstream in(text);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line.find(key) != std::string::npos ? 1 : 0;
    return n;
}

/// Same pixels and layers, bit for bit, whatever the files' headers say.
void
expectSamePixels(const std::string& a, const std::string& b)
{
    const Image x = readExr(a), y = readExr(b);
    ASSERT_EQ(x.width, y.width) << a;
    ASSERT_EQ(x.height, y.height) << a;
    EXPECT_TRUE(x.whole() && y.whole()) << a << " " << b;
    EXPECT_EQ(x.rgba, y.rgba) << a << " against " << b;
    EXPECT_EQ(x.layers, y.layers) << a << " against " << b;
}

class PipelineCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mDir = scratchFolder();
        fs::create_directories(mDir + "/full");
    }
    std::string mDir;
};

TEST_F(PipelineCli, TwentyFourFramesRenderResumeAndMergeFromTilesBitIdentically)
{
    const std::string in = writeFrames(mDir, 24);
    const std::string full = mDir + "/full/fog.####.exr";
    RunResult r = runZeta({"render", in, "-o", full, "--res", kRes, "--aov", "transmittance", "--frames", "1-24"},
                          kSequenceTimeout);
    expectSuccess(r);
    EXPECT_EQ(countLines(r.out, "frame "), 24) << r.out;
    std::vector<std::vector<char>> bytes;
    for (int f = 1; f <= 24; ++f) bytes.push_back(readBytes(framePath(full, f)));

    // An interrupted sequence: frames 7, 8 and 24 lost; --skip-existing renders those three.
    for (int f : {7, 8, 24}) fs::remove(framePath(full, f));
    r = runZeta({"render", in, "-o", full, "--res", kRes, "--aov", "transmittance", "--frames", "1-24",
                 "--skip-existing"},
                kSequenceTimeout);
    expectSuccess(r);
    EXPECT_EQ(countLines(r.out, "skipped"), 21) << r.out;
    for (int f = 1; f <= 24; ++f) EXPECT_EQ(readBytes(framePath(full, f)), bytes[std::size_t(f - 1)]) << "frame " << f;

    // Every frame as four tiles, then merged.
    fs::create_directories(mDir + "/parts");
    std::vector<std::string> parts;
    for (int t = 0; t < 4; ++t) {
        parts.push_back(mDir + "/parts/fog.####.tile" + std::to_string(t) + ".exr");
        r = runZeta({"render", in, "-o", parts.back(), "--res", kRes, "--aov", "transmittance", "--frames", "1-24",
                     "--tile", std::to_string(t) + "/4"},
                    kSequenceTimeout);
        expectSuccess(r);
    }
    std::vector<std::string> merge{"merge", "-o", mDir + "/merged.$F4.exr", "--frames", "1-24"};
    merge.insert(merge.end(), parts.begin(), parts.end());
    r = runZeta(merge, kSequenceTimeout);
    expectSuccess(r);
    EXPECT_EQ(countLines(r.out, "merged 4 parts"), 24) << r.out;
    for (int f = 1; f <= 24; ++f) expectSamePixels(framePath(mDir + "/merged.####.exr", f), framePath(full, f));
}

TEST_F(PipelineCli, CropsInAnyLayoutMergeToTheFullRender)
{
    const std::string in = writeFrames(mDir, 1);
    const std::string vdb = framePath(in, 1), full = mDir + "/full.exr";
    expectSuccess(runZeta({"render", vdb, "-o", full, "--res", kRes, "--jitter"}));
    std::vector<std::string> merge{"merge", "-o", mDir + "/merged.exr"};
    const char* crops[] = {"0,0,17,11", "17,0,40,11", "0,11,40,30"};
    for (int k = 0; k < 3; ++k) {
        merge.push_back(mDir + "/crop" + std::to_string(k) + ".exr");
        expectSuccess(runZeta({"render", vdb, "-o", merge.back(), "--res", kRes, "--jitter", "--crop", crops[k]}));
    }
    expectSuccess(runZeta(merge));
    expectSamePixels(mDir + "/merged.exr", full);
}

TEST_F(PipelineCli, BadSequencesAndTilesAreRefusedInOneLine)
{
    const std::string in = writeFrames(mDir, 2);
    const std::string out = mDir + "/full/fog.####.exr";
    expectRefusal(runZeta({"render", in, "-o", out, "--res", kRes, "--frames", "1-3"}), "fog.0003.vdb");
    expectRefusal(runZeta({"render", in, "-o", mDir + "/still.exr", "--res", kRes, "--frames", "1-2"}),
                  "frame pattern");
    expectRefusal(runZeta({"render", in, "-o", out, "--frames", "3-1"}), "--frames");
    expectRefusal(runZeta({"render", framePath(in, 1), "-o", mDir + "/a.exr", "--tile", "4/4"}), "--tile");
    expectRefusal(runZeta({"render", framePath(in, 1), "-o", mDir + "/a.exr", "--crop", "0,0,0,5"}), "--crop");
    expectRefusal(runZeta({"render", framePath(in, 1), "-o", mDir + "/a.png", "--tile", "0/2"}), ".exr");
    expectRefusal(runZeta({"render", framePath(in, 1), "-o", mDir + "/a.exr", "--skip-existing"}), "--frames");
    expectSuccess(runZeta({"render", framePath(in, 1), "-o", mDir + "/top.exr", "--res", kRes, "--tile", "0/2"}));
    expectRefusal(runZeta({"merge", "-o", mDir + "/m.exr", mDir + "/top.exr"}), "no part");
    EXPECT_FALSE(fs::exists(mDir + "/m.exr"));

    // --missing skip renders the frames that are there.
    const RunResult r = runZeta({"render", in, "-o", out, "--res", kRes, "--frames", "1-3", "--missing", "skip"});
    expectSuccess(r);
    EXPECT_EQ(countLines(r.out, "is missing"), 1) << r.out;
}

/// Full renders of frames 1..3 into dir/full/, for the farm recipes to match.
void
renderFull(const std::string& in, const std::string& dir)
{
    expectSuccess(runZeta({"render", in, "-o", dir + "/full/fog.####.exr", "--res", kRes, "--frames", "1-3"},
                          kSequenceTimeout));
}

std::string
farmScript(const char* name)
{
    return std::string(ZETA_SOURCE_DIR) + "/tools/farm/" + name;
}

TEST_F(PipelineCli, GnuParallelRecipeRendersFourTilesOfThreeFramesAsTheFullRenders)
{
    if (!fs::exists("/usr/bin/parallel")) GTEST_SKIP() << "GNU parallel is not installed (tools/setup.sh installs it)";
    const std::string in = writeFrames(mDir, 3);
    renderFull(in, mDir);
    ::setenv("ZETA", ZETA_EXE, 1);
    fs::create_directories(mDir + "/farm");
    const RunResult r = runProgram("/bin/bash", {farmScript("parallel_render.sh"), "-i", in, "-o",
                                                 mDir + "/farm/fog.####.exr", "-f", "1-3", "-t", "4", "-j", "2", "--",
                                                 "--res", kRes},
                                   kSequenceTimeout);
    expectSuccess(r);
    for (int f = 1; f <= 3; ++f) {
        expectSamePixels(framePath(mDir + "/farm/fog.####.exr", f), framePath(mDir + "/full/fog.####.exr", f));
    }
}

TEST_F(PipelineCli, SlurmArrayTasksRunAsSlurmRunsThemGiveTheFullRenders)
{
    // sbatch is not here; each array task is the script run with its SLURM_ARRAY_TASK_ID.
    const std::string in = writeFrames(mDir, 3);
    renderFull(in, mDir);
    ::setenv("ZETA", ZETA_EXE, 1);
    fs::create_directories(mDir + "/farm");
    const std::string out = mDir + "/farm/fog.####.exr";
    for (int task = 0; task < 3 * 4; ++task) {
        ::setenv("SLURM_ARRAY_TASK_ID", std::to_string(task).c_str(), 1);
        expectSuccess(runProgram("/bin/bash", {farmScript("slurm_render.sbatch"), in, out, "1", "3", "4", "--res", kRes},
                                 kSequenceTimeout));
    }
    ::unsetenv("SLURM_ARRAY_TASK_ID");
    std::vector<std::string> merge{"merge", "-o", out, "--frames", "1-3"};
    for (int t = 0; t < 4; ++t) merge.push_back(mDir + "/farm/parts/fog.####.tile" + std::to_string(t) + "of4.exr");
    expectSuccess(runZeta(merge));
    for (int f = 1; f <= 3; ++f) expectSamePixels(framePath(out, f), framePath(mDir + "/full/fog.####.exr", f));
}

} // namespace pipeline_cli_test
} // namespace zeta::test
