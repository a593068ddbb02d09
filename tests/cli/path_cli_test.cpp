/// @file path_cli_test.cpp
/// @brief --integrator path through the real executable: the scene file's keys give the
/// options' image, the variance layer and --stats' paths line, --tolerance, farm tiles merged
/// into the whole image byte for byte, and every bad option or key refused in one line with
/// nothing written.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace zeta::test {
namespace path_cli_test {

namespace fs = std::filesystem;

class PathCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mRoot = scratchFolder();
        fs::create_directories(mRoot + "/in");
        fs::create_directories(mRoot + "/out");
        initOpenVdb();
        mInput = mRoot + "/in/sphere.vdb";
        writeVdb(mInput, {fogSphere(12.0f, openvdb::Vec3f(0.0f))});
    }
    std::string out(const std::string& name) const { return mRoot + "/out/" + name; }
    /// A lit scene file over the sphere with @a render as its render object.
    std::string scene(const std::string& render) const
    {
        const std::string path = mRoot + "/in/scene.json";
        std::ofstream(path) << R"({"volume": {"file": "sphere.vdb"}, "medium": {"absorption": 0.05, "scattering": 0.5},
  "lights": [{"direction": [1, 1, 0], "intensity": 3}], "render": )"
                            << render << "}";
        return path;
    }
    RunResult render(const std::string& input, const std::vector<std::string>& extra) const
    {
        std::vector<std::string> args{"render", input, "--res", "24x18"};
        args.insert(args.end(), extra.begin(), extra.end());
        return runZeta(args);
    }
    void expectOutputEmpty() const { EXPECT_EQ(listFolder(mRoot + "/out"), std::vector<std::string>{}); }

    std::string mRoot, mInput;
};

TEST_F(PathCli, TheSceneFilesKeysGiveTheOptionsImageWithItsVarianceAndStats)
{
    const RunResult byKeys = render(
        scene(R"({"integrator": "path", "spp": 16, "max_bounces": 8, "seed": 3, "background": 0.2})"),
        {"-o", out("keys.exr"), "--aov", "variance"});
    ASSERT_EQ(byKeys.exitCode, 0) << byKeys;
    const RunResult byOptions = render(scene(R"({"background": 0.2})"),
                                       {"-o", out("options.exr"), "--aov", "variance", "--integrator", "path", "--spp",
                                        "16", "--max-bounces", "8", "--seed", "3", "--stats"});
    ASSERT_EQ(byOptions.exitCode, 0) << byOptions;
    const Image a = readExr(out("keys.exr")), b = readExr(out("options.exr"));
    EXPECT_EQ(a.rgba, b.rgba);
    ASSERT_EQ(a.layers.size(), 3u);
    for (const auto& [name, values] : a.layers) EXPECT_EQ(name.rfind("variance.", 0), 0u) << name;
    EXPECT_EQ(a.layers, b.layers);
    EXPECT_NE(byOptions.out.find("kernel      path tracing"), std::string::npos) << byOptions.out;
    EXPECT_NE(byOptions.out.find("multiple scattering (1 light, up to 8 bounces), the background as a light"),
              std::string::npos)
        << byOptions.out;
    EXPECT_NE(byOptions.out.find(" 0 samples above their majorant"), std::string::npos) << byOptions.out;
}

TEST_F(PathCli, ATolerancePathRenderAndItsTilesMergeIntoTheWholeImage)
{
    const std::string lit = scene("{}");
    const std::vector<std::string> path{"--integrator", "path", "--spp", "4", "--tolerance", "0.05"};
    std::vector<std::string> whole = path;
    whole.insert(whole.end(), {"-o", out("whole.exr")});
    ASSERT_EQ(render(lit, whole).exitCode, 0);
    std::vector<std::string> merge{"merge", "-o", out("merged.exr")};
    for (int t = 0; t < 3; ++t) {
        std::vector<std::string> part = path;
        const std::string file = out("part" + std::to_string(t) + ".exr");
        part.insert(part.end(), {"--tile", std::to_string(t) + "/3", "-o", file});
        ASSERT_EQ(render(lit, part).exitCode, 0);
        merge.push_back(file);
    }
    ASSERT_EQ(runZeta(merge).exitCode, 0);
    EXPECT_EQ(readExr(out("whole.exr")).rgba, readExr(out("merged.exr")).rgba);
}

TEST_F(PathCli, BadPathOptionsAndKeysAreRefusedAndWriteNothing)
{
    const std::string image = out("a.exr");
    const std::vector<std::pair<std::vector<std::string>, std::string>> options{
        {{"--integrator", "mc"}, "--integrator: mc is not one of march or path"},
        {{"--integrator", "path", "--spp", "0"}, "--spp 0: must be 1 to 1048576"},
        {{"--integrator", "path", "--spp", "2000000"}, "--spp 2000000: must be 1 to 1048576"},
        {{"--integrator", "path", "--spp", "many"}, "--spp 'many': expected an integer"},
        {{"--integrator", "path", "--max-bounces", "-1"}, "--max-bounces -1: must be 0 to 65536"},
        {{"--integrator", "path", "--max-bounces", "1.5"}, "--max-bounces '1.5': expected an integer"},
        {{"--spp", "8"}, "--spp is an option of --integrator path"},
        {{"--max-bounces", "8"}, "--max-bounces is an option of --integrator path"},
        {{"--aov", "variance"}, "--aov variance: the march is deterministic"},
        {{"--integrator", "path", "--tolerance", "0"}, "--tolerance 0: must be > 0"},
        {{"--integrator", "path", "--reference"}, "--reference is the march's step study"},
        {{"--integrator", "path", "--estimate-error"}, "--estimate-error is the march's step study"},
        {{"--integrator", "path", "--deep", out("d.exr")}, "--integrator path with --deep"},
        {{"--integrator", "path", "--aov", "depth"}, "--integrator path with --aov depth"},
        {{"--integrator", "path", "--shadows", "map"}, "--integrator path with --shadows map"},
        {{"--integrator", "path", "--quadrature", "linear"}, "--quadrature linear"},
        {{"--integrator", ""}, "--integrator '': an empty value"},
    };
    for (const auto& [extra, key] : options) {
        SCOPED_TRACE(key);
        std::vector<std::string> args = extra;
        args.insert(args.end(), {"-o", image});
        expectRefusal(render(mInput, args), key);
        expectOutputEmpty();
    }
    const std::vector<std::pair<std::string, std::string>> keys{
        {R"({"integrator": "mc"})", R"(scene.json: render.integrator: expected one of "march", "path", got "mc")"},
        {R"({"integrator": "path", "spp": 0})", "scene.json: render.spp: 0 is out of range [1, 1048576]"},
        {R"({"integrator": "path", "spp": 1.5})", "scene.json: render.spp: expected an integer, got 1.5"},
        {R"({"integrator": "path", "max_bounces": -2})", "scene.json: render.max_bounces: -2 is out of range [0, 65536]"},
        {R"({"integrator": "path", "tolerance": 0})", "scene.json: render.tolerance: 0 is out of range (0, inf)"},
        {R"({"spp": 8})", "scene.json: render.spp: is a setting of \"integrator\": \"path\""},
        {R"({"max_bounces": 8})", "scene.json: render.max_bounces: is a setting of \"integrator\": \"path\""},
    };
    for (const auto& [render, key] : keys) {
        SCOPED_TRACE(key);
        expectRefusal(this->render(scene(render), {"-o", image}), key);
        expectOutputEmpty();
    }
    const std::string folder = out("study");
    const std::vector<std::pair<std::vector<std::string>, std::string>> study{
        {{"--integrator", "path", "--spps", "0"}, "--spps 0: must be 1 to 1048576"},
        {{"--integrator", "path", "--spps", "4,x"}, "--spps '4,x'"},
        {{"--integrator", "path", "--spps", "2.5"}, "--spps 2.5: must be whole numbers"},
        {{"--integrator", "path", "--reference-spp", "0"}, "--reference-spp 0: must be 1 to 1048576"},
        {{"--integrator", "path", "--steps", "1"}, "--steps sweeps the march; --integrator path sweeps --spps"},
        {{"--spps", "4"}, "--spps is an option of --integrator path"},
        {{"--integrator", "metropolis"}, "--integrator: metropolis is not one of march or path"},
    };
    for (const auto& [extra, key] : study) {
        SCOPED_TRACE(key);
        std::vector<std::string> args{"study", mInput, "-o", folder};
        args.insert(args.end(), extra.begin(), extra.end());
        expectRefusal(runZeta(args), key);
        expectOutputEmpty();
    }
    expectRefusal(runZeta({"render", mInput, "--model", "vdb_render", "-o", image, "--integrator", "path"}),
                  "--integrator is an option of zeta's own model, not of --model vdb_render");
    expectOutputEmpty();
}

} // namespace path_cli_test
} // namespace zeta::test
