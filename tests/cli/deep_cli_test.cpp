/// @file deep_cli_test.cpp
/// @brief Deep EXRs through the real executable: `render --deep` beside the flat image (the
/// two agree once flattened, `zeta diff` says so and describes the deep file), `flatten
/// --holdout` against `render --clip`, farm tiles merged into the whole deep file byte for
/// byte, and every bad input refused in one line with nothing written.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/deep_image.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace zeta::test {
namespace deep_cli_test {

namespace fs = std::filesystem;

const std::string kRes = "40x30";

class DeepCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        const std::string root = scratchFolder();
        mOut = root + "/out";
        fs::create_directories(root + "/in");
        fs::create_directories(mOut);
        initOpenVdb();
        mInput = root + "/in/sphere.vdb";
        writeVdb(mInput, {fogSphere(12.0f, openvdb::Vec3f(0.0f))});
    }

    std::string out(const std::string& name) const { return mOut + "/" + name; }
    /// `render in/sphere.vdb --res 40x30 EXTRA...`
    RunResult render(const std::vector<std::string>& extra) const
    {
        std::vector<std::string> args{"render", mInput, "--res", kRes, "--extinction", "0.3"};
        args.insert(args.end(), extra.begin(), extra.end());
        return runZeta(args);
    }
    void expectOutputEmpty() const { EXPECT_EQ(listFolder(mOut), std::vector<std::string>{}); }

private:
    std::string mInput, mOut;
};

TEST_F(DeepCli, WritesADeepExrBesideTheFlatImageThatFlattensToIt)
{
    expectSuccess(render({"-o", out("flat.exr"), "--deep", out("deep.exr"), "--aov", "emission,transmittance"}));
    const DeepImage deep = readDeepExr(out("deep.exr"));
    EXPECT_EQ(deep.layers, (std::vector<std::string>{"emission.B", "emission.G", "emission.R"}));
    const DeepSummary s = summarizeDeep(deep);
    EXPECT_GT(s.pixelsWithSamples, 100u);
    EXPECT_LE(s.mostSamples, 32u) << "the default --deep-samples";

    const RunResult diff = runZeta({"diff", out("flat.exr"), out("deep.exr"), "--tolerance", "1e-5"});
    expectSuccess(diff);
    EXPECT_NE(diff.out.find("deep.exr: deep 40x30, " + std::to_string(s.samples) + " samples in " +
                            std::to_string(s.pixelsWithSamples) + " of 1200 pixels"),
              std::string::npos)
        << diff;
    EXPECT_NE(diff.out.find("layers emission.B emission.G emission.R; compared flattened"), std::string::npos) << diff;
    EXPECT_NE(diff.out.find("within tolerance"), std::string::npos) << diff;

    expectSuccess(runZeta({"flatten", out("deep.exr"), "-o", out("flattened.exr")}));
    const Image flat = readExr(out("flat.exr")), flattened = readExr(out("flattened.exr"));
    EXPECT_LE(compareImages(flat, flattened).maxAbs, 1e-5);
    expectSuccess(runZeta({"flatten", out("deep.exr"), "-o", out("flattened.png")}));
    expectPng(out("flattened.png"), 40, 30);
}

TEST_F(DeepCli, FewerDeepSamplesHoldTheSameFlatImage)
{
    expectSuccess(render({"--deep", out("deep4.exr"), "--deep-samples", "4", "-o", out("flat.exr")}));
    EXPECT_LE(summarizeDeep(readDeepExr(out("deep4.exr"))).mostSamples, 4u);
    expectSuccess(runZeta({"diff", out("flat.exr"), out("deep4.exr"), "--tolerance", "1e-5"}));
}

TEST_F(DeepCli, AHoldoutIsTheRenderClippedAtItsDepthWithinTheSamplesShare)
{
    expectSuccess(render({"--deep", out("deep.exr"), "--deep-samples", "64"}));
    const DeepSummary s = summarizeDeep(readDeepExr(out("deep.exr")));
    const std::string z = std::to_string(0.5 * (s.zMin + s.zMax));
    expectSuccess(runZeta({"flatten", out("deep.exr"), "-o", out("held.exr"), "--holdout", z}));
    expectSuccess(render({"-o", out("clipped.exr"), "--clip", "0," + z}));
    // A sample holds at most 1/64 of its pixel's opacity (and its first step's).
    EXPECT_LE(compareImages(readExr(out("held.exr")), readExr(out("clipped.exr"))).maxAbs, 1.0 / 64.0);
}

TEST_F(DeepCli, TilesMergeIntoTheWholeDeepFileByteForByte)
{
    expectSuccess(render({"--deep", out("whole.exr"), "--aov", "emission"}));
    std::vector<std::string> merge{"merge", "-o", out("merged.exr")};
    for (const char* tile : {"0/3", "1/3", "2/3"}) {
        const std::string part = out(std::string("part") + tile[0] + ".exr");
        expectSuccess(render({"--deep", part, "--aov", "emission", "--tile", tile}));
        merge.push_back(part);
    }
    const RunResult merged = runZeta(merge);
    expectSuccess(merged);
    EXPECT_NE(merged.out.find("merged 3 deep parts"), std::string::npos) << merged;
    EXPECT_EQ(readBytes(out("merged.exr")), readBytes(out("whole.exr")));
    expectRefusal(runZeta({"merge", "-o", out("mixed.exr"), out("part0.exr"), out("whole.exr"), out("part1.exr")}),
                  "is in another part too");
    expectSuccess(render({"-o", out("flat.exr")}));
    expectRefusal(runZeta({"merge", "-o", out("mixed.exr"), out("part0.exr"), out("flat.exr")}),
                  "is flat, " + out("part0.exr") + " is deep: merge deep parts and flat parts apart");
    EXPECT_FALSE(fs::exists(out("mixed.exr")));
}

TEST_F(DeepCli, BadDeepAndClipOptionsAreRefusedAndWriteNothing)
{
    const std::string deep = out("deep.exr");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"--deep", out("deep.png")}, "--deep " + out("deep.png") + ": must end in .exr"},
        {{"-o", deep, "--deep", deep}, "--deep " + deep + ": is already an output; give it its own file"},
        {{"--deep", deep, "--deep-samples", "0"}, "--deep-samples '0': expected an integer from 1 to 4096"},
        {{"--deep", deep, "--deep-samples", "5000"}, "--deep-samples '5000': expected an integer from 1 to 4096"},
        {{"--deep", deep, "--deep-samples", "abc"}, "--deep-samples 'abc': expected an integer"},
        {{"-o", out("a.exr"), "--deep-samples", "8"}, "--deep-samples 8: no output is deep; give --deep FILE.exr"},
        {{"--deep", deep, "--exr-compression", "piz"}, "a deep EXR takes --exr-compression none or zips"},
        {{"--deep", deep, "--quadrature", "linear"}, "--quadrature linear: this rule is kept"},
        {{"--deep", deep, "--deep"}, "--deep"},
        {{"-o", out("a.exr"), "--clip", "5"}, "--clip 5: must be two numbers NEAR,FAR"},
        {{"-o", out("a.exr"), "--clip", "5,2"}, "--clip 5,2: must be NEAR,FAR with 0 <= NEAR < FAR"},
        {{"-o", out("a.exr"), "--clip", "-1,2"}, "--clip -1,2: must be NEAR,FAR with 0 <= NEAR < FAR"},
        {{"-o", out("a.exr"), "--clip", "nan,2"}, "--clip 'nan,2': expected finite numbers"},
        {{"-o", out("a.exr"), "--clip", ""}, "--clip '': an empty value"},
        {{"--deep", ""}, "--deep '': an empty value"},
    };
    for (const auto& [args, key] : cases) {
        SCOPED_TRACE(key);
        expectRefusal(render(args), key);
        expectOutputEmpty();
    }
    std::vector<std::string> vdbRender{"render", out("../in/sphere.vdb"), "--model", "vdb_render", "-o", out("v.exr")};
    for (const std::vector<std::string>& extra : {std::vector<std::string>{"--deep", deep},
                                                  std::vector<std::string>{"--clip", "0,5"}}) {
        std::vector<std::string> args = vdbRender;
        args.insert(args.end(), extra.begin(), extra.end());
        expectRefusal(runZeta(args), extra[0] + " is an option of zeta's own model, not of --model vdb_render");
        expectOutputEmpty();
    }
}

TEST_F(DeepCli, FlattenRefusesWhatIsNotADeepFileAndBadDepths)
{
    expectSuccess(render({"-o", out("flat.exr"), "--deep", out("deep.exr")}));
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{out("flat.exr"), "-o", out("x.exr")}, out("flat.exr") + ": is not a deep EXR (zeta render --deep writes one)"},
        {{out("none.exr"), "-o", out("x.exr")}, out("none.exr") + ": no such file"},
        {{out("deep.exr"), "-o", out("x.exr"), "--holdout", "-1"}, "--holdout -1: must be a depth >= 0"},
        {{out("deep.exr"), "-o", out("x.exr"), "--holdout", "near"}, "--holdout 'near'"},
        {{out("deep.exr"), "-o", out("x.tif")}, "-o " + out("x.tif") + ": the output must end in .exr or .png"},
        {{out("deep.exr"), "-o", out("deep.exr")}, "-o " + out("deep.exr") + ": is the input file"},
        {{out("deep.exr")}, "-o"},
    };
    for (const auto& [args, key] : cases) {
        SCOPED_TRACE(key);
        std::vector<std::string> full{"flatten"};
        full.insert(full.end(), args.begin(), args.end());
        expectRefusal(runZeta(full), key);
        EXPECT_EQ(listFolder(out("")), (std::vector<std::string>{"deep.exr", "flat.exr"}));
    }
}

} // namespace deep_cli_test
} // namespace zeta::test
