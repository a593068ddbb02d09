/// @file scene_cli_test.cpp
/// @brief Scene files, AOVs and `--model vdb_render` through the real `zeta` executable: a
/// scene file renders and writes what it names, CLI options override it, a bad one is refused
/// in one line naming the file and the JSON path with nothing written, AOV layers land in the
/// EXR, and the vdb_render model reproduces /usr/bin/vdb_render.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace zeta::test {
namespace scene_cli_test {

namespace fs = std::filesystem;
using nlohmann::json;

/// "WxH", as --res takes it.
std::string
resolution(int width, int height)
{
    return std::to_string(width) + "x" + std::to_string(height);
}

/// The scene file's own image size, and the smaller one the CLI overrides it with.
constexpr int kFileWidth = 24, kFileHeight = 18;
constexpr int kCliWidth = 16, kCliHeight = 12;

/// The lit test volume: a fog sphere (voxel 1) at the origin, dense enough to cast shadows.
const std::string kSphereName = "sphere.vdb";
constexpr float kSphereRadius = 6.0f;

/// The grey test volume for the AOVs: a faint box, so that T stays well away from 0 and 1.
const std::string kBoxName = "box.vdb";
constexpr int kBoxSide = 8;
constexpr float kFaintDensity = 0.05f;

/// The lit scene's medium and light (any values that scatter and cast shadows).
constexpr double kAbsorption = 0.2, kScattering = 0.8, kLightIntensity = 2.0;
const std::vector<double> kLightDirection{0.3, 1.0, 0.2};

/// Where the scene files send their outputs: a folder beside them, named relatively.
const std::string kOutFolder = "out";

/// The transmittance layer (a product) and alpha (a sum) are kept apart; they agree to float rounding.
constexpr double kTransmittanceTolerance = 1e-6;

/// An image shows the volume: this much mean alpha at least.
constexpr double kMinMeanAlpha = 0.02;

/// vdb_render parity: RMSE over every R, G, B and A value (they are expected to be bit-identical).
constexpr double kMaxVdbRenderRmse = 1e-3;
constexpr const char* kVdbRender = "/usr/bin/vdb_render";
/// smoke1's plume spans world y from about -12 to 93: a camera 250 units down +z, level with
/// its middle, sees all of it.
constexpr int kVdbRenderWidth = 160, kVdbRenderHeight = 120;
const std::string kSmokeEye = "0,40,250", kSmokeLookat = "0,40,0";
/// Both renderers get two threads (the image does not depend on it).
const std::string kThreads = "2";

/// A scene with one directional light on a scattering medium; its volume and outputs are
/// named relative to the scene file's folder.
json
litScene()
{
    json light = {{"direction", kLightDirection}, {"intensity", kLightIntensity}};
    json outputs = json::array();
    outputs.push_back({{"path", kOutFolder + "/lit.exr"}});
    outputs.push_back({{"path", kOutFolder + "/lit.png"}});
    json scene;
    scene["volume"] = {{"file", kSphereName}};
    scene["medium"] = {{"absorption", kAbsorption}, {"scattering", kScattering}};
    scene["lights"] = json::array({light});
    scene["render"] = {{"resolution", {kFileWidth, kFileHeight}}, {"shadows", "exact"}};
    scene["outputs"] = outputs;
    return scene;
}

/// The rest of the --stats line that starts with @a label ("" if there is none).
std::string
statsLine(const std::string& out, const std::string& label)
{
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind(label + " ", 0) == 0) {
            const std::size_t value = line.find_first_not_of(' ', label.size());
            return value == std::string::npos ? "" : line.substr(value);
        }
    }
    return "";
}

/// The shadow samples of "samples     N primary, M shadow"; -1 if the line is not there.
long long
shadowSamples(const std::string& out)
{
    const std::string line = statsLine(out, "samples");
    const std::size_t comma = line.find(", ");
    if (comma == std::string::npos || line.find(" shadow", comma) == std::string::npos) return -1;
    return std::stoll(line.substr(comma + 2));
}

/// The layer named @a name of @a image, or nullptr.
const std::vector<float>*
layer(const Image& image, const std::string& name)
{
    for (const auto& [n, values] : image.layers) {
        if (n == name) return &values;
    }
    return nullptr;
}

/// @brief Each test gets a fresh scratch folder holding the test volumes, the scene files and
/// an empty output folder `out/`; refusals must leave `out/` empty.
class SceneCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mDir = scratchFolder();
        fs::create_directories(outDir());
        writeVdb(path(kSphereName), {fogSphere(kSphereRadius, openvdb::Vec3f(0.0f))});
        writeVdb(path(kBoxName),
                 {voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(kBoxSide - 1)), kFaintDensity)});
    }

    /// @a name in the scratch folder.
    std::string path(const std::string& name) const { return mDir + "/" + name; }
    std::string outDir() const { return path(kOutFolder); }
    std::string outPath(const std::string& name) const { return outDir() + "/" + name; }

    /// Writes @a text as the scene file @a name and returns its path.
    std::string writeScene(const std::string& text, const std::string& name = "scene.json") const
    {
        const std::string file = path(name);
        std::ofstream(file) << text;
        return file;
    }
    std::string writeScene(const json& scene) const { return writeScene(scene.dump(2)); }

    void expectOutputEmpty() const { EXPECT_EQ(listFolder(outDir()), std::vector<std::string>{}); }

private:
    std::string mDir;
};

// ---------------------------------------------------------------------------------------
// A scene file renders, and writes what it names

TEST_F(SceneCli, LitSceneWritesEveryOutputItNamesBesideTheSceneFile)
{
    const RunResult r = runZeta({"render", writeScene(litScene()), "--stats"});
    expectSuccess(r);
    EXPECT_EQ(r.err, "") << r;
    // "out/..." resolved against the scene file's folder, not the test's working folder.
    EXPECT_EQ(listFolder(outDir()), (std::vector<std::string>{"lit.exr", "lit.png"})) << r;
    EXPECT_NE(r.out.find("zeta: wrote " + outPath("lit.exr") + " " + outPath("lit.png")), std::string::npos) << r;

    const Image image = readExr(outPath("lit.exr"));
    EXPECT_EQ(image.width, kFileWidth);
    EXPECT_EQ(image.height, kFileHeight);
    EXPECT_GT(channelMean(image, 3), kMinMeanAlpha) << "the sphere is in view";
    EXPECT_GT(channelMean(image, 0), 0.0) << "the light scatters toward the eye";
    expectPng(outPath("lit.png"), kFileWidth, kFileHeight);

    EXPECT_NE(statsLine(r.out, "effects").find("single scattering"), std::string::npos) << r;
    EXPECT_GT(shadowSamples(r.out), 0) << r;
}

TEST_F(SceneCli, AbsorptionOnlyVdbInputShootsNoShadowRays)
{
    // A .vdb input is absorption 1 with source 1; --emission 0,0,0 leaves absorption alone.
    const RunResult r = runZeta({"render", path(kSphereName), "-o", outPath("absorption.exr"), "--res",
                                 resolution(kCliWidth, kCliHeight), "--emission", "0,0,0", "--stats"});
    expectSuccess(r);
    EXPECT_EQ(statsLine(r.out, "effects"), "absorption") << r;
    EXPECT_EQ(shadowSamples(r.out), 0) << r;
    EXPECT_GT(channelMean(readExr(outPath("absorption.exr")), 3), kMinMeanAlpha);
}

TEST_F(SceneCli, CliOptionsOverrideTheSceneFile)
{
    const std::string other = outPath("other.exr");
    const RunResult r = runZeta({"render", writeScene(litScene()), "--res", resolution(kCliWidth, kCliHeight), "-o",
                                 other, "--shadows", "cache", "--stats"});
    expectSuccess(r);
    // -o replaces the file's outputs: lit.exr and lit.png are not written.
    EXPECT_EQ(listFolder(outDir()), std::vector<std::string>{"other.exr"}) << r;
    EXPECT_NE(r.out.find("zeta: wrote " + other + " ("), std::string::npos) << r;

    const Image image = readExr(other);
    EXPECT_EQ(image.width, kCliWidth);
    EXPECT_EQ(image.height, kCliHeight);
    EXPECT_EQ(metadataValue(image, "zeta:shadows").rfind("cache", 0), 0u) << metadataValue(image, "zeta:shadows");
    EXPECT_NE(statsLine(r.out, "effects").find("single scattering"), std::string::npos) << r;
}

/// The lit scene as it ships, its shadows from the map against exact shadow rays at the same
/// steps (shadow step = step, as zeta study runs them): the issue's bound on the image, with
/// no shadow ray marched and the map's memory in --stats.
TEST_F(SceneCli, ShadowMapOfTheLitSmokeMatchesExactShadowsAtTheSameSteps)
{
    const std::string scene = std::string(ZETA_SOURCE_DIR) + "/assets/scenes/smoke_lit.json";
    const std::string exact = outPath("exact.exr"), mapped = outPath("map.exr");
    expectSuccess(runZeta({"render", scene, "-o", exact, "--res", "160x120", "--shadow-step", "0.5"}));
    const RunResult r = runZeta({"render", scene, "-o", mapped, "--res", "160x120", "--shadow-step", "0.5", "--shadows",
                                 "map", "--stats"});
    expectSuccess(r);
    EXPECT_EQ(shadowSamples(r.out), 0) << r;
    EXPECT_NE(statsLine(r.out, "side data").find("shadow maps "), std::string::npos) << r;
    EXPECT_EQ(statsLine(r.out, "side data").find("shadow maps 0.0"), std::string::npos) << r;
    const Image image = readExr(mapped);
    EXPECT_EQ(metadataValue(image, "zeta:shadows").rfind("map", 0), 0u) << metadataValue(image, "zeta:shadows");
    const ImageDifference d = compareImages(readExr(exact), image);
    ASSERT_TRUE(d.sameSize);
    EXPECT_LE(d.rms, 5e-4) << d.describe();
    EXPECT_GT(channelMean(image, 3), kMinMeanAlpha) << "the plume is in view";
}

// ---------------------------------------------------------------------------------------
// Bad scene files: one line naming the file and where in it, nothing written

struct BadSceneCase {
    const char* name;            ///< test name suffix
    std::string (*text)();       ///< the scene file's contents
    const char* key;             ///< follows "<scene file>: " on the one stderr line
};

void
PrintTo(const BadSceneCase& c, std::ostream* os)
{
    *os << c.name;
}

/// The lit scene with a second light whose colour has two numbers.
std::string
lightColorOfTwoNumbers()
{
    json scene = litScene();
    scene["lights"].push_back({{"direction", kLightDirection}, {"color", {1.0, 1.0}}});
    return scene.dump(2);
}

std::string
unknownRenderKey()
{
    json scene = litScene();
    scene["render"]["resolutoin"] = {kFileWidth, kFileHeight};
    return scene.dump(2);
}

std::string
unknownTopLevelKey()
{
    json scene = litScene();
    scene["lighting"] = json::array();
    return scene.dump(2);
}

/// The lit scene cut off after its first line: no closing brace.
std::string
syntaxError()
{
    const std::string text = litScene().dump(2);
    return text.substr(0, text.find('\n', text.find('\n') + 1));
}

std::string
missingVolumeFile()
{
    json scene = litScene();
    scene["volume"]["file"] = "missing.vdb";
    return scene.dump(2);
}

std::string
resolutionAsText()
{
    json scene = litScene();
    scene["render"]["resolution"] = resolution(kFileWidth, kFileHeight);
    return scene.dump(2);
}

std::string
aovsOnThePng()
{
    json scene = litScene();
    scene["outputs"][1]["aovs"] = json::array({"depth"});
    return scene.dump(2);
}

class SceneCliBadFile : public SceneCli, public ::testing::WithParamInterface<BadSceneCase> {};

TEST_P(SceneCliBadFile, IsRefusedNamingTheFileAndJsonPath)
{
    const std::string scene = writeScene(GetParam().text());
    const RunResult r = runZeta({"render", scene});
    expectRefusal(r, scene + ": " + GetParam().key);
    EXPECT_EQ(r.err.rfind("zeta: error: ", 0), 0u) << r;
    expectOutputEmpty();
}

const std::vector<BadSceneCase> kBadScenes{
    {"LightColorOfTwoNumbers", lightColorOfTwoNumbers, "lights[1].color: expected 3 numbers"},
    {"UnknownRenderKey", unknownRenderKey, "render.resolutoin: unknown key"},
    {"UnknownTopLevelKey", unknownTopLevelKey, "lighting: unknown key"},
    {"SyntaxError", syntaxError, "line 2, column "},
    {"MissingVolumeFile", missingVolumeFile, "volume.file: "},
    {"ResolutionAsText", resolutionAsText, "render.resolution: expected"},
    {"AovsOnThePng", aovsOnThePng, "outputs[1].aovs: "},
};

INSTANTIATE_TEST_SUITE_P(Cases, SceneCliBadFile, ::testing::ValuesIn(kBadScenes),
                         [](const ::testing::TestParamInfo<BadSceneCase>& info) { return info.param.name; });

TEST_F(SceneCli, MissingVolumeFileIsNamed)
{
    // The message must say which volume is missing, not only where the scene file names it.
    const RunResult r = runZeta({"render", writeScene(missingVolumeFile())});
    expectRefusal(r, "volume.file: " + path("missing.vdb") + ": no such file");
    expectOutputEmpty();
}

// ---------------------------------------------------------------------------------------
// AOV layers

TEST_F(SceneCli, AovLayersAreWrittenAndTransmittanceIsOneMinusAlpha)
{
    const std::string exr = outPath("aovs.exr");
    const RunResult r = runZeta({"render", path(kBoxName), "-o", exr, "--res", resolution(kCliWidth, kCliHeight),
                                 "--aov", "transmittance,depth,samples"});
    expectSuccess(r);
    const Image image = readExr(exr);
    std::vector<std::string> names;
    for (const auto& l : image.layers) names.push_back(l.first);
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"depth.Z", "depth_mean.Z", "samples.Y", "transmittance.B",
                                               "transmittance.G", "transmittance.R"}));

    const std::vector<float>* t[3] = {layer(image, "transmittance.R"), layer(image, "transmittance.G"),
                                      layer(image, "transmittance.B")};
    ASSERT_TRUE(t[0] && t[1] && t[2]);
    int crossing = 0;  // pixels whose ray meets the box: the check is not all T = 1
    for (int j = 0; j < image.height; ++j) {
        for (int i = 0; i < image.width; ++i) {
            const double alpha = image.pixel(i, j)[3];
            const std::size_t p = std::size_t(j) * image.width + i;  // layers hold one value a pixel
            crossing += alpha > 0.0;
            for (int c = 0; c < 3; ++c) {
                // A grey medium: every channel's T is 1 - A.
                ASSERT_NEAR((*t[c])[p], 1.0 - alpha, kTransmittanceTolerance)
                    << "pixel (" << i << "," << j << ") channel " << c;
            }
        }
    }
    EXPECT_GT(crossing, 0);
    const std::size_t centre = std::size_t(image.height / 2) * image.width + image.width / 2;
    ASSERT_NE(layer(image, "samples.Y"), nullptr);
    EXPECT_GT((*layer(image, "samples.Y"))[centre], 0.0f) << "the centre ray samples the box";
}

TEST_F(SceneCli, UnknownAovIsRefused)
{
    expectRefusal(runZeta({"render", path(kBoxName), "-o", outPath("x.exr"), "--aov", "bogus"}), "--aov bogus");
    expectOutputEmpty();
}

TEST_F(SceneCli, AovOnAPngOutputIsRefused)
{
    expectRefusal(runZeta({"render", path(kBoxName), "-o", outPath("x.png"), "--aov", "depth"}), "--aov");
    expectOutputEmpty();
}

TEST_F(SceneCli, AovWithoutAnOutputIsRefused)
{
    // --aov names the layers of -o's EXR; with a scene file's outputs it would be dropped unseen.
    expectRefusal(runZeta({"render", writeScene(litScene()), "--aov", "depth"}), "--aov");
    expectOutputEmpty();
}

// ---------------------------------------------------------------------------------------
// --model vdb_render

TEST_F(SceneCli, VdbRenderModelMatchesVdbRender)
{
    if (!fs::exists(kVdbRender)) {
        FAIL() << kVdbRender << " is missing: libopenvdb-tools is needed (tools/setup.sh installs it)";
    }
    if (!fs::exists(smokePath())) GTEST_SKIP() << "shared asset missing: " << smokePath();
    const std::string res = resolution(kVdbRenderWidth, kVdbRenderHeight);
    const std::string mine = outPath("zeta.exr"), theirs = outPath("vdb_render.exr");
    expectSuccess(runZeta({"render", smokePath(), "-o", mine, "--model", "vdb_render", "--res", res, "--translate",
                           kSmokeEye, "--lookat", kSmokeLookat, "--threads", kThreads}));
    const RunResult v = runProgram(kVdbRender, {smokePath(), theirs, "-res", res, "-translate", kSmokeEye, "-lookat",
                                                kSmokeLookat, "-cpus", kThreads});
    ASSERT_EQ(v.exitCode, 0) << v;

    const Image a = readExr(mine), b = readExr(theirs);
    const ImageDifference d = compareImages(a, b);
    std::cout << "[ parity   ] zeta --model vdb_render vs vdb_render, smoke1 " << res << ": rmse " << d.rms
              << ", max |diff| " << d.maxAbs << std::endl;
    ::testing::Test::RecordProperty("max_abs_diff", std::to_string(d.maxAbs));
    ASSERT_TRUE(d.sameSize);
    EXPECT_LE(d.rms, kMaxVdbRenderRmse) << d.describe();
    EXPECT_GT(channelMean(b, 3), kMinMeanAlpha) << "the plume is in view";
}

TEST_F(SceneCli, VdbRenderModelRefusesASceneFile)
{
    expectRefusal(runZeta({"render", writeScene(litScene()), "--model", "vdb_render", "-o", outPath("x.exr")}),
                  "--model vdb_render");
    expectOutputEmpty();
}

} // namespace scene_cli_test
} // namespace zeta::test
