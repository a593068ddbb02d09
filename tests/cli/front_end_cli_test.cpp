/// @file front_end_cli_test.cpp
/// @brief What a new user meets around the images, through the real `zeta` executable: a
/// misspelt option or command names the nearest one and the command's help; one spelling of
/// an output for every command; options that conflict or do nothing are refused or said in
/// one line, by the same rules as the scene file; an unwritable output is refused before the
/// render; a large render is announced; an empty image says why; --help groups its options
/// with their types and defaults; every image carries its zeta:* attributes; counts a user
/// compares do not change between runs.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace zeta::test {
namespace front_end_cli_test {

namespace fs = std::filesystem;

const std::string kRes = "24x18";

/// Lines of @a text that are not empty.
std::vector<std::string>
linesOf(const std::string& text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty()) lines.push_back(line);
    }
    return lines;
}

bool
contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

/// Each test gets a scratch folder with a small fog box in it.
class FrontEndCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mDir = scratchFolder();
        mBox = mDir + "/box.vdb";
        writeVdb(mBox, {voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(7)), 0.5f)});
    }

    const std::string& dir() const { return mDir; }
    const std::string& box() const { return mBox; }
    std::string out(const std::string& name) const { return mDir + "/" + name; }

    /// `zeta render BOX -o OUT --res 24x18 EXTRA...` (no --res if EXTRA sets one)
    RunResult render(const std::vector<std::string>& extra, const std::string& output = "") const
    {
        std::vector<std::string> args{"render", mBox, "-o", output.empty() ? out("image.exr") : output};
        if (std::find(extra.begin(), extra.end(), "--res") == extra.end()) args.insert(args.end(), {"--res", kRes});
        args.insert(args.end(), extra.begin(), extra.end());
        return runZeta(args);
    }

    /// The one warning line a successful run printed, checked to be one line naming @a key.
    static void expectOneWarning(const RunResult& r, const std::string& key)
    {
        expectSuccess(r);
        const std::vector<std::string> lines = linesOf(r.err);
        ASSERT_EQ(lines.size(), 1u) << r;
        EXPECT_EQ(lines[0].rfind("zeta: warning: ", 0), 0u) << r;
        EXPECT_TRUE(contains(lines[0], key)) << "the warning does not name " << key << "\n" << r;
    }

private:
    std::string mDir, mBox;
};

// ---------------------------------------------------------------------------------------
// Misspelt options and commands

TEST_F(FrontEndCli, UnknownOptionNamesTheNearestOneAndTheCommandsHelp)
{
    const RunResult r = render({"--stpe", "1"});
    expectRefusal(r, "unknown option --stpe (did you mean --step?)");
    EXPECT_TRUE(contains(r.err, "see zeta render --help")) << r;
    EXPECT_FALSE(contains(r.err, "The following arguments were not expected")) << r;
    EXPECT_FALSE(fs::exists(out("image.exr")));
}

TEST_F(FrontEndCli, VdbRenderSpellingOfAnOptionNamesTheLongOne)
{
    const RunResult r = runZeta({"render", box(), "-o", out("image.exr"), "-res", "320x240"});
    expectRefusal(r, "(did you mean --res?)");
    EXPECT_TRUE(contains(r.err, "-res")) << r;
}

TEST_F(FrontEndCli, MisspeltCommandNamesTheNearestOne)
{
    const RunResult r = runZeta({"rendr", box()});
    expectRefusal(r, "unknown command rendr (did you mean render?)");
    EXPECT_TRUE(contains(r.err, "see zeta --help")) << r;
}

TEST_F(FrontEndCli, AnOptionFarFromEveryOtherIsNamedWithoutAGuess)
{
    const RunResult r = render({"--zzzzzzzzzz"});
    expectRefusal(r, "unknown option --zzzzzzzzzz; see zeta render --help");
}

// ---------------------------------------------------------------------------------------
// One spelling of an output

TEST_F(FrontEndCli, EveryCommandTakesOAndOutForItsOutput)
{
    expectSuccess(runZeta({"render", box(), "--out", out("a.exr"), "--res", kRes}));
    EXPECT_TRUE(fs::exists(out("a.exr")));
    expectSuccess(runZeta({"convert", box(), "-o", out("b.vdb")}));
    EXPECT_TRUE(fs::exists(out("b.vdb")));
    expectSuccess(runZeta({"convert", box(), "--out", out("c.vdb")}));
    EXPECT_TRUE(fs::exists(out("c.vdb")));
    expectSuccess(runZeta({"cloud", "--radius", "16", "--threshold", "-1", "-o", out("d.vdb")}));
    EXPECT_TRUE(fs::exists(out("d.vdb")));
}

// ---------------------------------------------------------------------------------------
// Conflicting and ignored options: the scene file's rules

TEST_F(FrontEndCli, FovWithOrthoIsRefusedAsTheSceneFileRefusesIt)
{
    expectRefusal(render({"--fov", "30", "--ortho", "10"}), "--fov and --ortho");
    EXPECT_FALSE(fs::exists(out("image.exr")));
}

TEST_F(FrontEndCli, FromLevelSetOnAFogVolumeIsSaidInOneLine)
{
    expectOneWarning(render({"--from-level-set"}), "--from-level-set: the grid is not a level set");
    std::ofstream(out("scene.json")) << R"({"volume": {"file": "box.vdb", "from_level_set": true},
        "render": {"resolution": [24, 18]}, "outputs": [{"path": "scene.exr"}]})";
    expectOneWarning(runZeta({"render", out("scene.json")}), "--from-level-set: the grid is not a level set");
}

TEST_F(FrontEndCli, ShadowCacheWithoutLightsIsSaidInOneLine)
{
    expectOneWarning(render({"--shadows", "cache"}), "--shadows cache: the scene has no lights");
}

// ---------------------------------------------------------------------------------------
// Outputs that cannot be written, found before the render

TEST_F(FrontEndCli, AnOutputInAFolderNoFileCanBeMadeInIsRefusedBeforeTheRender)
{
    // /proc exists and looks writable to root, but no file can be created in it.
    const RunResult r = render({"--stats"}, "/proc/a.exr");
    expectRefusal(r, "/proc/a.exr");
    EXPECT_FALSE(contains(r.err, "zeta-tmp")) << "the message names the temporary file\n" << r;
    EXPECT_FALSE(contains(r.out, "rays")) << "it rendered first\n" << r;
}

// ---------------------------------------------------------------------------------------
// Long renders are announced; empty images say why

TEST_F(FrontEndCli, ALargeRenderIsAnnouncedInOneLineBeforeItStarts)
{
    // 1e11 samples by the estimate, but each ray stops at the per-ray cap: quick to run.
    const RunResult r = render({"--res", "2x1", "--step", "1e-10", "--min-transmittance", "0"});
    expectSuccess(r);
    const std::vector<std::string> lines = linesOf(r.err);
    ASSERT_GE(lines.size(), 1u) << r;
    EXPECT_EQ(lines[0].rfind("zeta: note: a large render: ", 0), 0u) << r;
    EXPECT_TRUE(contains(lines[0], "samples")) << r;
    EXPECT_EQ(std::count_if(lines.begin(), lines.end(), [](const std::string& l) { return contains(l, "note:"); }), 1)
        << r;
}

TEST_F(FrontEndCli, AnEmptyGridSaysItHasNoActiveVoxels)
{
    initOpenVdb();
    auto empty = openvdb::FloatGrid::create(0.0f);
    empty->setName("density");
    writeVdb(out("empty.vdb"), {empty});
    const RunResult r = runZeta({"render", out("empty.vdb"), "-o", out("empty.exr"), "--res", kRes});
    expectOneWarning(r, "the image is empty: ");
    EXPECT_TRUE(contains(r.err, "has no active voxels")) << r;
}

TEST_F(FrontEndCli, ACameraThatMissesTheVolumeSaysSo)
{
    expectOneWarning(render({"--eye", "0,0,-100", "--lookat", "0,0,-200"}), "the camera misses the volume");
}

TEST_F(FrontEndCli, AZeroDensityScaleSaysTheExtinctionIsZero)
{
    std::ofstream(out("scene.json")) << R"({"volume": {"file": "box.vdb"}, "medium": {"density_scale": 0, "source": 1},
        "render": {"resolution": [24, 18]}, "outputs": [{"path": "zero.exr"}]})";
    expectOneWarning(runZeta({"render", out("scene.json")}), "the extinction is 0");
}

TEST_F(FrontEndCli, AnEmptyCloudSaysItHasNoActiveVoxels)
{
    const RunResult r = runZeta({"cloud", "--radius", "128", "-o", out("cloud.vdb")});
    expectOneWarning(r, "no active voxels");
    EXPECT_TRUE(fs::exists(out("cloud.vdb")));
}

TEST_F(FrontEndCli, MoreThreadsThanCoresAreSaidInZetasWords)
{
    const RunResult r = render({"--threads", "4096"});
    expectSuccess(r);
    EXPECT_FALSE(contains(r.err, "TBB")) << r;
    // A machine of 4096 cores or more says nothing.
    if (!r.err.empty()) expectOneWarning(r, "--threads 4096: this machine runs ");
}

// ---------------------------------------------------------------------------------------
// --help, --stats and the images' attributes

TEST_F(FrontEndCli, RenderHelpGroupsOptionsWithTypesAndEachModelsDefaults)
{
    const RunResult r = runZeta({"render", "--help"});
    expectSuccess(r);
    for (const char* part : {"Camera and image", "Medium (zeta model)", "Numerics (zeta model)", "Outputs",
                             "Lights and shadows", "Farm tiles and sequences", "vdb_render model",
                             "riemann|max|linear|exact", "trilinear|nearest", "WxH", "default 640x480",
                             "--model vdb_render: 1920x1080", "horizontal", "riemann (default)"}) {
        EXPECT_TRUE(contains(r.out, part)) << "help lacks " << part << "\n" << r;
    }
    // No option's value is the bare TEXT CLI11 shows when it is told nothing.
    EXPECT_FALSE(contains(r.out, " TEXT ")) << r;
}

TEST_F(FrontEndCli, StatsCountOneThreadInTheSingular)
{
    const RunResult r = render({"--stats", "--threads", "1"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "on 1 thread\n")) << r;
}

TEST_F(FrontEndCli, StatsSayTheSideDataAndHowManyBricksTheRaysFilled)
{
    // A close camera sees part of the box: its rays reach some bricks, not all.
    const RunResult near = render({"--stats", "--eye", "3.5,3.5,30", "--lookat", "3.5,3.5,3.5", "--fov", "2"});
    expectSuccess(near);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(near.out, m, std::regex("side data   [0-9.]+ MiB: span mask [0-9.]+, bricks [0-9.]+ "
                                                          "\\(([0-9]+) of ([0-9]+) filled\\), dense 0.0, shadow caches 0.0, shadow maps 0.0, majorants 0.0\n")))
        << near;
    EXPECT_GT(std::stoull(m[1]), 0u) << near;
    EXPECT_LT(std::stoull(m[1]), std::stoull(m[2])) << near;
    const RunResult dense = render({"--stats", "--dense"});
    expectSuccess(dense);
    EXPECT_TRUE(std::regex_search(dense.out, std::regex("bricks 0.0 \\(0 of 0 filled\\), dense "))) << dense;
}

TEST_F(FrontEndCli, ReferenceStatsSayItsStepAndItsWholeTime)
{
    const RunResult r = render({"--stats", "--reference"});
    expectSuccess(r);
    EXPECT_TRUE(std::regex_search(r.out, std::regex("reference   step [0-9.e-]+ voxels \\(converged"))) << r;
    std::smatch total, wrote;
    ASSERT_TRUE(std::regex_search(r.out, total, std::regex("total       ([0-9.]+) s"))) << r;
    ASSERT_TRUE(std::regex_search(r.out, wrote, std::regex("\\(24x18, ([0-9.]+) s\\)"))) << r;
    EXPECT_EQ(total[1], wrote[1]) << r;
}

TEST_F(FrontEndCli, VdbRenderModelImagesCarryTheirSettings)
{
    expectSuccess(runZeta({"render", box(), "--model", "vdb_render", "-o", out("v.exr"), "--res", kRes, "--translate",
                           "4,4,40"}));
    const Image image = readExr(out("v.exr"));
    EXPECT_EQ(metadataValue(image, "zeta:model"), "vdb_render");
    EXPECT_TRUE(contains(metadataValue(image, "zeta:grid"), "box.vdb:density"));
    EXPECT_EQ(metadataValue(image, "zeta:absorb"), "0.1,0.1,0.1");
    EXPECT_EQ(metadataValue(image, "zeta:shadows"), "exact");
    EXPECT_TRUE(contains(metadataValue(image, "zeta:camera"), "persp translate=4,4,40")) << metadataValue(image, "zeta:camera");
}

TEST_F(FrontEndCli, ShadowCacheSampleCountsAreTheSameEveryRun)
{
    std::vector<std::string> counts;
    for (int run = 0; run < 4; ++run) {
        const RunResult r = runZeta({"render", std::string(ZETA_REPO_ASSETS) + "/scenes/smoke_lit.json", "-o",
                                     out("lit.exr"), "--res", "64x48", "--shadows", "cache", "--threads", "2",
                                     "--stats"});
        expectSuccess(r);
        std::smatch m;
        ASSERT_TRUE(std::regex_search(r.out, m, std::regex("samples +[0-9]+ primary, [0-9]+ shadow"))) << r;
        counts.push_back(m[0]);
    }
    for (const std::string& c : counts) EXPECT_EQ(c, counts[0]);
}

TEST_F(FrontEndCli, VdbRenderShadowCacheSampleCountsAreTheSameEveryRun)
{
    std::vector<std::string> counts;
    for (int run = 0; run < 4; ++run) {
        const RunResult r = runZeta({"render", std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", "--model", "vdb_render", "-o", out("v.exr"), "--res",
                                     "96x54", "--shadows", "cache", "--threads", "2", "--stats"});
        expectSuccess(r);
        std::smatch m;
        ASSERT_TRUE(std::regex_search(r.out, m, std::regex("samples +[0-9]+ primary, [0-9]+ shadow"))) << r;
        counts.push_back(m[0]);
    }
    for (const std::string& c : counts) EXPECT_EQ(c, counts[0]);
}

// ---------------------------------------------------------------------------------------
// The documentation's own examples

/// The first ```json block of docs/scene-file.md.
std::string
schemaExample()
{
    std::ifstream in(std::string(ZETA_SOURCE_DIR) + "/docs/scene-file.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const std::size_t start = doc.find("```json\n");
    const std::size_t end = doc.find("```", start + 8);
    if (start == std::string::npos || end == std::string::npos) return "";
    return doc.substr(start + 8, end - start - 8);
}

TEST_F(FrontEndCli, TheSceneFileSchemaExampleRendersVerbatimBesideSmoke1)
{
    const std::string example = schemaExample();
    ASSERT_FALSE(example.empty()) << "docs/scene-file.md has no ```json example";
    fs::copy_file(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", out("smoke1.vdb"));
    std::ofstream(out("example.json")) << example;
    const RunResult r = runZeta({"render", out("example.json"), "--res", "32x24"});
    expectSuccess(r);
    EXPECT_EQ(r.err, "") << r;
    EXPECT_TRUE(fs::exists(out("smoke.exr")));
    EXPECT_TRUE(fs::exists(out("smoke.png")));
}

} // namespace front_end_cli_test
} // namespace zeta::test
