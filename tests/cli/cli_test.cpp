/// @file cli_test.cpp
/// @brief The real `zeta` executable run as a user would: every bad input must end in
/// exit code 2, one line on stderr that names the problem, and no file written.

#include "support/cli_runner.h"
#include "support/row_vector.h"
#include "support/test_volumes.h"
#include "zeta/accuracy_study.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <openvdb/openvdb.h>

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace zeta::test {
namespace cli_test {

namespace fs = std::filesystem;

/// Small images keep the whole suite fast.
constexpr int kWidth = 32, kHeight = 24;
const std::string kRes = std::to_string(kWidth) + "x" + std::to_string(kHeight);

bool
allFinite(const Image& image)
{
    return std::all_of(image.rgba.begin(), image.rgba.end(), [](float v) { return std::isfinite(v); });
}

/// Alpha (1 - T) of the pixel at the image centre.
float
centreAlpha(const Image& image)
{
    return image.pixel(image.width / 2, image.height / 2)[3];
}

/// The side of the test box, in voxels; its interior is what the centre ray crosses.
constexpr int kBoxSide = 16;

/// A small fog box of constant density (voxel size 1), named "density".
openvdb::FloatGrid::Ptr
smallBox(float density)
{
    return voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(kBoxSide - 1)), density);
}

/// A vector grid with a few active voxels.
openvdb::Vec3SGrid::Ptr
velocityGrid()
{
    initOpenVdb();
    auto grid = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    grid->setName("velocity");
    auto acc = grid->getAccessor();
    for (int i = 0; i < kBoxSide; ++i) acc.setValueOn(openvdb::Coord(i, 0, 0), openvdb::Vec3s(1.0f, 0.0f, 0.0f));
    return grid;
}

/// @brief Each test gets a fresh scratch folder with an input folder and an empty output
/// folder; refusals must leave the output folder empty.
class Cli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mRoot = scratchFolder();
        mIn = mRoot + "/in";
        mOut = mRoot + "/out";
        fs::create_directories(mIn);
        fs::create_directories(mOut);
    }

    const std::string& inDir() const { return mIn; }
    const std::string& outDir() const { return mOut; }

    /// Write @a grids as in/NAME and return its path.
    std::string writeInput(const std::string& name, const openvdb::GridPtrVec& grids) const
    {
        const std::string path = mIn + "/" + name;
        writeVdb(path, grids);
        return path;
    }

    /// A small valid fog volume in the input folder.
    std::string boxInput() const { return writeInput("box.vdb", {smallBox(0.5f)}); }

    /// `render INPUT -o out/image.exr --res 32x24 EXTRA...` (no --res if EXTRA sets one).
    RunResult render(const std::string& input, const std::vector<std::string>& extra = {},
                     const std::string& output = "") const
    {
        std::vector<std::string> args{"render", input, "-o", output.empty() ? mOut + "/image.exr" : output};
        if (std::find(extra.begin(), extra.end(), "--res") == extra.end()) {
            args.push_back("--res");
            args.push_back(kRes);
        }
        args.insert(args.end(), extra.begin(), extra.end());
        return runZeta(args);
    }

    void expectOutputEmpty() const { EXPECT_EQ(listFolder(mOut), std::vector<std::string>{}); }

    void skipWithoutSmoke() const
    {
        if (!fs::exists(smokePath())) GTEST_SKIP() << "shared asset missing: " << smokePath();
    }

private:
    std::string mRoot, mIn, mOut;
};

// ---------------------------------------------------------------------------------------
// Help and info

TEST_F(Cli, TopLevelHelpListsSubcommands)
{
    const RunResult r = runZeta({"--help"});
    expectSuccess(r);
    EXPECT_NE(r.out.find("render"), std::string::npos) << r;
    EXPECT_NE(r.out.find("info"), std::string::npos) << r;
}

TEST_F(Cli, RenderHelpListsOptions)
{
    const RunResult r = runZeta({"render", "--help"});
    expectSuccess(r);
    for (const char* option : {"--output", "--png", "--grid", "--sampler", "--quadrature", "--step", "--extinction",
                               "--emission", "--eye", "--lookat", "--fov", "--ortho", "--res", "--threads",
                               "--sanitize", "--from-level-set", "--min-transmittance", "--table-size"}) {
        EXPECT_NE(r.out.find(option), std::string::npos) << "help lacks " << option << "\n" << r;
    }
}

TEST_F(Cli, NoSubcommandIsRefused)
{
    expectRefusal(runZeta({}), "subcommand");
}

TEST_F(Cli, InfoDescribesSmoke)
{
    skipWithoutSmoke();
    const RunResult r = runZeta({"info", smokePath()});
    expectSuccess(r);
    EXPECT_EQ(r.err, "");
    // Labels, and the values this asset is known to have.
    for (const char* line : {"smoke1.vdb: 1 grid", "grid 'density'", "type          float (scalar: renderable)",
                             "class         fog volume", "voxel size    (0.47619, 0.47619, 0.47619) (uniform)",
                             "active voxels 1049275", "leaf nodes    3117", "active tiles  0",
                             "index bbox    [1,2,1] -> [111,223,112] (111x222x112)", "world bbox    (",
                             "value range   ", "background    0", "memory        "}) {
        EXPECT_NE(r.out.find(line), std::string::npos) << "info lacks '" << line << "'\n" << r;
    }
}

/// Two grids named 'density': a dense box first, a faint one second.
class CliDuplicateNames : public Cli {
protected:
    static constexpr float kDense = 2.0f, kFaint = 0.01f;

    std::string input() const { return writeInput("twins.vdb", {smallBox(kDense), smallBox(kFaint)}); }
};

TEST_F(CliDuplicateNames, InfoListsBoth)
{
    const RunResult r = runZeta({"info", input()});
    expectSuccess(r);
    EXPECT_EQ(r.err, "") << "duplicate names are legal: no warning";
    EXPECT_NE(r.out.find("2 grids"), std::string::npos) << r;
    EXPECT_NE(r.out.find("grid 'density'\n"), std::string::npos) << r;
    EXPECT_NE(r.out.find("grid 'density[1]'\n"), std::string::npos) << r;
}

TEST_F(CliDuplicateNames, GridSelectorPicksTheKthGrid)
{
    const std::string in = input();
    const std::string first = outDir() + "/first.exr", second = outDir() + "/second.exr";
    for (const auto& [selector, image] : {std::pair{"density", first}, std::pair{"density[1]", second}}) {
        const RunResult r = render(in, {"--grid", selector}, image);
        expectSuccess(r);
        EXPECT_EQ(r.err, "") << r;
    }
    const Image a = readExr(first), b = readExr(second);
    EXPECT_GT(compareImages(a, b).maxAbs, 0.5) << "density[1] rendered the same grid as density";

    // The centre ray crosses the whole box: alpha = 1 - exp(-sigma * rho * side).
    const double faintAlpha = -std::expm1(-double(kFaint) * kBoxSide);
    constexpr double kAlphaTolerance = 0.02;
    EXPECT_GT(centreAlpha(a), 0.99f);
    EXPECT_NEAR(centreAlpha(b), faintAlpha, kAlphaTolerance);
    EXPECT_NE(metadataValue(b, "zeta:grid").find("density[1]"), std::string::npos);

    // Without --grid the first grid named 'density' is the default.
    const std::string byDefault = outDir() + "/default.exr";
    expectSuccess(render(in, {}, byDefault));
    EXPECT_EQ(compareImages(a, readExr(byDefault)).maxAbs, 0.0);
}

// ---------------------------------------------------------------------------------------
// Bad input files

TEST_F(Cli, MissingInputIsRefused)
{
    const std::string missing = inDir() + "/no-such-volume.vdb";
    expectRefusal(render(missing), "no-such-volume.vdb: no such file");
    expectRefusal(runZeta({"info", missing}), "no-such-volume.vdb: no such file");
    expectOutputEmpty();
}

TEST_F(Cli, DirectoryInputIsRefused)
{
    const std::string folder = inDir() + "/folder.vdb";
    fs::create_directories(folder);
    expectRefusal(render(folder), "folder.vdb: is a directory");
    expectRefusal(runZeta({"info", folder}), "folder.vdb: is a directory");
    expectOutputEmpty();
}

TEST_F(Cli, TextFileIsRefused)
{
    const std::string text = inDir() + "/notes.vdb";
    std::ofstream(text) << "this is a text file, not an OpenVDB file\n";
    expectRefusal(render(text), "notes.vdb: not a readable VDB file");
    expectRefusal(runZeta({"info", text}), "notes.vdb: not a readable VDB file");
    expectOutputEmpty();
}

TEST_F(Cli, TruncatedVdbIsRefusedAtEveryCut)
{
    skipWithoutSmoke();
    const std::vector<char> whole = readBytes(smokePath());
    constexpr std::size_t kCutNearEnd = 100;
    // Cuts in the header, the file metadata, the first grid's metadata and topology, and the voxel buffers.
    const std::vector<std::size_t> cuts{1, 10, 100, 300, 1000, 100000, whole.size() / 2, whole.size() - kCutNearEnd,
                                        whole.size() - 1};
    for (const std::size_t cut : cuts) {
        SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(whole.size()));
        const std::string path = inDir() + "/cut-" + std::to_string(cut) + ".vdb";
        writeBytes(path, std::vector<char>(whole.begin(), whole.begin() + std::ptrdiff_t(cut)));
        expectRefusal(render(path), "cut-" + std::to_string(cut) + ".vdb");
        expectRefusal(runZeta({"info", path}), "cut-" + std::to_string(cut) + ".vdb");
        expectOutputEmpty();
    }
}

TEST_F(Cli, CorruptedVdbNeverCrashes)
{
    skipWithoutSmoke();
    const std::vector<char> whole = readBytes(smokePath());
    constexpr int kVariants = 6, kFlipsPerVariant = 8;
    // The header and grid descriptors come first; flips land in the grid data after them.
    constexpr std::size_t kDataStart = 1000;
    for (int seed = 1; seed <= kVariants; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        std::mt19937 rng(seed);
        std::uniform_int_distribution<std::size_t> where(kDataStart, whole.size() - 1);
        std::uniform_int_distribution<int> bit(0, 7);
        std::vector<char> bytes = whole;
        for (int f = 0; f < kFlipsPerVariant; ++f) {
            const std::size_t at = where(rng);
            bytes[at] ^= char(1 << bit(rng));
        }
        const std::string path = inDir() + "/corrupt-" + std::to_string(seed) + ".vdb";
        writeBytes(path, bytes);

        const std::string image = outDir() + "/corrupt-" + std::to_string(seed) + ".exr";
        const RunResult r = render(path, {}, image);
        ASSERT_FALSE(r.timedOut) << r;
        ASSERT_EQ(r.signal, 0) << r;
        if (r.exitCode == 0) {
            // The flips hit values that are still valid densities: the image must be sound.
            const Image picture = readExr(image);
            EXPECT_EQ(picture.width, kWidth);
            EXPECT_EQ(picture.height, kHeight);
            EXPECT_TRUE(allFinite(picture));
            fs::remove(image);
        } else {
            expectRefusal(r, "corrupt-" + std::to_string(seed) + ".vdb");
        }
        EXPECT_EQ(tempFilesIn(outDir()), std::vector<std::string>{});
    }
    expectOutputEmpty();
}

// ---------------------------------------------------------------------------------------
// Grid selection

TEST_F(Cli, FileWithoutScalarGridIsRefused)
{
    const std::string in = writeInput("vectors.vdb", {velocityGrid()});
    const RunResult r = render(in);
    expectRefusal(r, "no scalar float or double grid");
    EXPECT_NE(r.err.find("'velocity' (vec3s)"), std::string::npos) << r;
    expectOutputEmpty();
}

TEST_F(Cli, UnknownGridIsRefusedListingTheGrids)
{
    const std::string in = writeInput("mixed.vdb", {smallBox(0.5f), velocityGrid()});
    const RunResult r = render(in, {"--grid", "temperature"});
    expectRefusal(r, "no grid 'temperature'");
    EXPECT_NE(r.err.find("'density' (float)"), std::string::npos) << r;
    EXPECT_NE(r.err.find("'velocity' (vec3s)"), std::string::npos) << r;
    expectOutputEmpty();
}

TEST_F(Cli, VectorGridIsRefused)
{
    const std::string in = writeInput("mixed.vdb", {smallBox(0.5f), velocityGrid()});
    const RunResult r = render(in, {"--grid", "velocity"});
    expectRefusal(r, "grid 'velocity' is a vec3s grid");
    expectOutputEmpty();
}

TEST_F(Cli, LevelSetNeedsFromLevelSet)
{
    const std::string sphere = std::string(ZETA_SHARED_ASSETS) + "/sphere_levelset.vdb";
    if (!fs::exists(sphere)) GTEST_SKIP() << "shared asset missing: " << sphere;
    const RunResult refused = render(sphere);
    expectRefusal(refused, "level set");
    EXPECT_NE(refused.err.find("--from-level-set"), std::string::npos) << refused;
    expectOutputEmpty();

    const std::string image = outDir() + "/sphere.exr";
    expectSuccess(render(sphere, {"--from-level-set"}, image));
    const Image picture = readExr(image);
    EXPECT_TRUE(allFinite(picture));
    EXPECT_GT(centreAlpha(picture), 0.0f) << "the centre ray crosses the sphere's interior";
}

// ---------------------------------------------------------------------------------------
// Bad option values: refused before any work, naming the option.

struct BadOptionCase {
    const char* name;               ///< test name suffix
    std::vector<std::string> args;  ///< added to `render box.vdb -o out/image.exr`
    const char* key;                ///< what the one stderr line must contain
};

void
PrintTo(const BadOptionCase& c, std::ostream* os)
{
    *os << c.name;
}

class CliBadOption : public Cli, public ::testing::WithParamInterface<BadOptionCase> {};

TEST_P(CliBadOption, IsRefused)
{
    const std::string in = boxInput();
    expectRefusal(render(in, GetParam().args), GetParam().key);
    expectOutputEmpty();
}

const std::vector<BadOptionCase> kBadOptions{
    {"ResZeroWidth", {"--res", "0x10"}, "--res '0'"},
    {"ResNegativeWidth", {"--res", "-5x10"}, "--res '-5'"},
    {"ResOneNumber", {"--res", "10"}, "--res '10'"},
    {"ResNotANumber", {"--res", "abcx10"}, "--res 'abc'"},
    {"StepZero", {"--step", "0"}, "--step 0"},
    {"StepNegative", {"--step", "-1"}, "--step -1"},
    {"StepNaN", {"--step", "nan"}, "--step 'nan'"},
    {"StepInf", {"--step", "inf"}, "--step 'inf'"},
    {"StepOverflow", {"--step", "1e999"}, "--step '1e999'"},
    {"StepTrailingText", {"--step", "0.5abc"}, "--step '0.5abc'"},
    {"ExtinctionNegative", {"--extinction", "-1"}, "--extinction -1"},
    {"FovZero", {"--fov", "0"}, "--fov 0"},
    {"Fov180", {"--fov", "180"}, "--fov 180"},
    {"EmissionTwoNumbers", {"--emission", "1,2"}, "--emission '1,2'"},
    {"EmissionNaN", {"--emission", "1,nan,1"}, "--emission '1,nan,1'"},
    {"ThreadsNegative", {"--threads", "-1"}, "--threads -1: must be 0 (all cores) to 4096"},
    {"TableSizeZero", {"--table-size", "0"}, "--table-size 0: must be 1 to 16777216"},
    {"MinTransmittanceOne", {"--min-transmittance", "1"}, "--min-transmittance 1"},
    {"OrthoZero", {"--ortho", "0"}, "--ortho 0"},
    {"UpZero", {"--up", "0,0,0"}, "--up 0,0,0"},
    {"EyeAtLookat", {"--eye", "1,2,3", "--lookat", "1,2,3"}, "--eye and --lookat are the same point"},
    {"UnknownOption", {"--bogus"}, "--bogus"},
    {"UnknownSampler", {"--sampler", "cubic"}, "--sampler: cubic"},
    {"UnknownQuadrature", {"--quadrature", "simpson"}, "--quadrature: simpson"},
    {"UnknownShadows", {"--shadows", "maps"}, "--shadows: maps is not one of exact, cache or map"},
    {"UnknownSimd", {"--simd", "neon"}, "--simd: neon is not one of auto, off, avx2 or avx512"},
    {"UnknownSimdWithTheVdbRenderModel", {"--model", "vdb_render", "--simd", "neon"},
     "--simd: neon is not one of auto, off, avx2 or avx512"},
    {"ShadowMapWithTheVdbRenderModel", {"--model", "vdb_render", "--shadows", "map"},
     "--shadows: map is not a mode of --model vdb_render: give exact or cache"},
    {"OptionWithoutValue", {"--step"}, "--step"},
    {"EmptySimd", {"--simd", ""}, "--simd '': an empty value (give one, or leave the option out)"},
    {"EmptyZeta", {"--zeta", ""}, "--zeta '': an empty value"},
    {"EmptyStep", {"--step", ""}, "--step"},
    {"EmptySimdWithTheVdbRenderModel", {"--model", "vdb_render", "--simd", ""}, "--simd '': an empty value"},
    {"EmptyAov", {"--aov", ""}, "--aov '': an empty value"},
    {"UnknownExrCompression", {"--exr-compression", "lzw"}, "--exr-compression: lzw is not one of zip, none, zips"},
    {"EmptyExrCompression", {"--exr-compression", ""}, "--exr-compression '': an empty value"},
    {"ExrHalfNotABoolean", {"--exr-half=maybe"}, "--exr-half = maybe"},
};

INSTANTIATE_TEST_SUITE_P(Values, CliBadOption, ::testing::ValuesIn(kBadOptions),
                         [](const ::testing::TestParamInfo<BadOptionCase>& info) { return info.param.name; });

// ---------------------------------------------------------------------------------------
// Outputs that cannot be written

TEST_F(Cli, OutputFolderMissingIsRefused)
{
    const std::string in = boxInput();
    expectRefusal(render(in, {}, outDir() + "/missing-folder/image.exr"), "missing-folder does not exist");
    expectRefusal(render(in, {"--png", outDir() + "/missing-folder/image.png"}), "missing-folder does not exist");
    expectOutputEmpty();
}

TEST_F(Cli, OutputThatIsAFolderIsRefused)
{
    const std::string in = boxInput();
    const std::string folder = outDir() + "/taken.exr";
    fs::create_directories(folder);
    expectRefusal(render(in, {}, folder), "taken.exr: is a folder");
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_EQ(listFolder(folder), std::vector<std::string>{});
    EXPECT_EQ(listFolder(outDir()), std::vector<std::string>{"taken.exr"});
}

TEST_F(Cli, OutputWithBadExtensionIsRefused)
{
    const std::string in = boxInput();
    expectRefusal(render(in, {}, outDir() + "/image.jpg"), "image.jpg: the output must end in .exr or .png");
    expectRefusal(render(in, {"--png", outDir() + "/preview.jpg"}), "--png");
    expectRefusal(render(in, {"--png", outDir() + "/b.png"}, outDir() + "/a.png"), "give one PNG output");
    expectOutputEmpty();
}

TEST_F(Cli, ExrHalfAndCompressionWriteThatFormat)
{
    const std::string in = boxInput();
    const std::string full = outDir() + "/full.exr", small = outDir() + "/small.exr";
    expectSuccess(render(in, {}, full));
    expectSuccess(render(in, {"--exr-half", "--exr-compression", "piz", "--aov", "transmittance"}, small));
    EXPECT_TRUE(exrFormatOf(full) == ExrFormat{});
    EXPECT_TRUE((exrFormatOf(small) == ExrFormat{true, ExrCompression::Piz}));
    // The same pixels, rounded to halves; the AOV layer too.
    const Image a = readExr(full), b = readExr(small);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    for (std::size_t i = 0; i < a.rgba.size(); ++i) ASSERT_EQ(float(Imath::half(a.rgba[i])), b.rgba[i]) << i;
    ASSERT_EQ(b.layers.size(), 3u);
}

TEST_F(Cli, ExrCarriesTheCameraAsStandardAttributes)
{
    const std::string in = boxInput(), image = outDir() + "/image.exr";
    expectSuccess(render(in, {"--eye", "0.3,0.2,3", "--lookat", "0.1,0.1,0.1"}, image));
    const Image back = readExr(image);
    ASSERT_TRUE(back.camera.has_value());
    // The look-at point projects to the image's centre, the eye to camera space's origin.
    const std::array<double, 4> ndc = timesRow(openvdb::Vec3d(0.1), back.camera->worldToNDC);
    EXPECT_NEAR(ndc[0] / ndc[3], 0.5, 1e-6);
    EXPECT_NEAR(ndc[1] / ndc[3], 0.5, 1e-6);
    const std::array<double, 4> eye = timesRow(openvdb::Vec3d(0.3, 0.2, 3.0), back.camera->worldToCamera);
    EXPECT_NEAR(std::abs(eye[0]) + std::abs(eye[1]) + std::abs(eye[2]), 0.0, 1e-5);
    EXPECT_GT(back.camera->screenWindowWidth, 0.0);
    // vdb_render's model writes its camera too.
    const std::string vdb = outDir() + "/vdb.exr";
    expectSuccess(render(in, {"--model", "vdb_render"}, vdb));
    EXPECT_TRUE(readExr(vdb).camera.has_value());
}

TEST_F(Cli, ExrFormatWithoutAnExrOutputIsRefused)
{
    const std::string in = boxInput();
    expectRefusal(render(in, {"--exr-half"}, outDir() + "/image.png"), "--exr-half: no output is an .exr");
    expectRefusal(render(in, {"--exr-compression", "zips"}, outDir() + "/image.png"),
                  "--exr-compression zips: no output is an .exr");
    expectOutputEmpty();
}

TEST_F(Cli, MergeKeepsThePartsFormatAndRefusesMixedOnes)
{
    const std::string in = boxInput();
    const std::string top = outDir() + "/top.exr", bottom = outDir() + "/bottom.exr", merged = outDir() + "/merged.exr";
    const std::string full = outDir() + "/full.exr";
    const std::vector<std::string> format{"--exr-half", "--exr-compression", "zips"};
    expectSuccess(render(in, format, full));
    auto withTile = [&](const char* tile) {
        std::vector<std::string> args = format;
        args.insert(args.end(), {"--tile", tile});
        return args;
    };
    expectSuccess(render(in, withTile("0/2"), top));
    expectSuccess(render(in, withTile("1/2"), bottom));
    expectSuccess(runZeta({"merge", "-o", merged, top, bottom}));
    EXPECT_TRUE((exrFormatOf(merged) == ExrFormat{true, ExrCompression::Zips}));
    EXPECT_EQ(readExr(merged).rgba, readExr(full).rgba);
    EXPECT_TRUE(readExr(merged).camera == readExr(full).camera) << "the camera attributes";
    // A part written as floats does not merge with halves.
    expectSuccess(render(in, {"--tile", "1/2"}, bottom));
    const std::string mixed = outDir() + "/mixed.exr";
    expectRefusal(runZeta({"merge", "-o", mixed, top, bottom}), "bottom.exr: its channels or compression differ");
    EXPECT_FALSE(std::filesystem::exists(mixed));
}

TEST_F(Cli, OutputOverTheInputIsRefused)
{
    const std::vector<char> original = readBytes(boxInput());
    // A .vdb name is refused by its extension; a VDB named .exr or .png must be recognised as the input.
    for (const std::string name : {"box.vdb", "volume.exr", "volume.png"}) {
        SCOPED_TRACE(name);
        const std::string in = inDir() + "/" + name;
        writeBytes(in, original);
        // A different spelling of the same path, so only the file's identity can tell.
        const std::string same = inDir() + "/../in/./" + name;
        expectRefusal(render(in, {}, same), name);
        EXPECT_EQ(readBytes(in), original) << "the input was changed";
        EXPECT_EQ(tempFilesIn(inDir()), std::vector<std::string>{});
    }
    expectRefusal(render(inDir() + "/volume.png", {"--png", inDir() + "/volume.png"}), "is the input file");
    EXPECT_EQ(readBytes(inDir() + "/volume.png"), original);
    expectOutputEmpty();
}

TEST_F(Cli, OutputFolderWithoutWritePermissionIsRefused)
{
    // Root may write anywhere, so a read-only folder proves nothing there.
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
    const std::string in = boxInput();
    const std::string locked = outDir() + "/locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const RunResult r = render(in, {}, locked + "/image.exr");
    fs::permissions(locked, fs::perms::owner_all);
    expectRefusal(r, "is not writable");
    EXPECT_EQ(listFolder(locked), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------
// Voxels a fog volume cannot hold

/// Where the bad values go: single leaf voxels, or one whole tile.
enum class BadPlace { Voxels, Tile };

struct BadVoxelCase {
    const char* name;
    float value;
    BadPlace place;
    const char* kind;  ///< the word the message uses: "NaN", "infinite", "negative"
};

void
PrintTo(const BadVoxelCase& c, std::ostream* os)
{
    *os << c.name;
}

/// Bad leaf voxels per case (inside the box, so they replace good ones).
constexpr int kBadVoxels = 3;
/// A level-1 tile spans one leaf node: 8^3 voxels.
constexpr int kTileLevel = 1;
constexpr std::uint64_t kTileVoxels = 512;

class CliBadVoxels : public Cli, public ::testing::WithParamInterface<BadVoxelCase> {
protected:
    /// The small box with the case's bad values, and how many voxels they cover.
    std::string input(std::uint64_t& count) const
    {
        const BadVoxelCase& c = GetParam();
        auto grid = smallBox(0.5f);
        if (c.place == BadPlace::Voxels) {
            auto acc = grid->getAccessor();
            for (int k = 0; k < kBadVoxels; ++k) acc.setValueOn(openvdb::Coord(k + 4, 7, 7), c.value);
            count = kBadVoxels;
        } else {
            // Beside the box, at a leaf-aligned origin, so it stays a tile.
            grid->tree().addTile(kTileLevel, openvdb::Coord(kBoxSide, 0, 0), c.value, /*active=*/true);
            count = kTileVoxels;
        }
        return writeInput(std::string(c.name) + ".vdb", {grid});
    }
};

TEST_P(CliBadVoxels, RefusedByDefault)
{
    std::uint64_t count = 0;
    const std::string in = input(count);
    const RunResult r = render(in);
    expectRefusal(r, std::to_string(count) + " " + GetParam().kind);
    EXPECT_NE(r.err.find("--sanitize"), std::string::npos) << "the message should say how to go on\n" << r;
    expectOutputEmpty();
}

TEST_P(CliBadVoxels, SanitizeRendersAndWarns)
{
    std::uint64_t count = 0;
    const std::string in = input(count);
    const std::string image = outDir() + "/image.exr";
    const RunResult r = render(in, {"--sanitize"}, image);
    expectSuccess(r);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one warning line\n" << r;
    EXPECT_NE(r.err.find("zeta: warning: "), std::string::npos) << r;
    EXPECT_NE(r.err.find(std::to_string(count) + " " + GetParam().kind), std::string::npos) << r;
    ASSERT_TRUE(fs::exists(image)) << r;
    const Image picture = readExr(image);
    EXPECT_TRUE(allFinite(picture));
    EXPECT_GT(channelMean(picture, 3), 0.0) << "the good voxels still render";
    EXPECT_EQ(listFolder(outDir()), std::vector<std::string>{"image.exr"});
}

const std::vector<BadVoxelCase> kBadVoxelCases{
    {"NaNVoxels", std::numeric_limits<float>::quiet_NaN(), BadPlace::Voxels, "NaN"},
    {"InfVoxels", std::numeric_limits<float>::infinity(), BadPlace::Voxels, "infinite"},
    {"NegativeVoxels", -1.0f, BadPlace::Voxels, "negative"},
    {"NaNTile", std::numeric_limits<float>::quiet_NaN(), BadPlace::Tile, "NaN"},
    {"InfTile", std::numeric_limits<float>::infinity(), BadPlace::Tile, "infinite"},
    {"NegativeTile", -1.0f, BadPlace::Tile, "negative"},
};

INSTANTIATE_TEST_SUITE_P(Values, CliBadVoxels, ::testing::ValuesIn(kBadVoxelCases),
                         [](const ::testing::TestParamInfo<BadVoxelCase>& info) { return info.param.name; });

TEST_F(Cli, MixedBadVoxelsAreAllCounted)
{
    auto grid = smallBox(0.5f);
    auto acc = grid->getAccessor();
    acc.setValueOn(openvdb::Coord(1, 1, 1), std::numeric_limits<float>::quiet_NaN());
    acc.setValueOn(openvdb::Coord(2, 2, 2), std::numeric_limits<float>::infinity());
    acc.setValueOn(openvdb::Coord(3, 3, 3), -std::numeric_limits<float>::infinity());
    acc.setValueOn(openvdb::Coord(4, 4, 4), -0.25f);
    const std::string in = writeInput("mixed.vdb", {grid});
    expectRefusal(render(in), "1 NaN, 2 infinite, 1 negative voxels");
    expectOutputEmpty();
}

// ---------------------------------------------------------------------------------------
// Outputs that are written

TEST_F(Cli, PngOutputIsAValidPng)
{
    const std::string in = boxInput();
    const std::string png = outDir() + "/image.png";
    const RunResult r = render(in, {}, png);
    expectSuccess(r);
    EXPECT_NE(r.out.find("zeta: wrote " + png), std::string::npos) << r;
    expectPng(png, kWidth, kHeight);
    EXPECT_EQ(listFolder(outDir()), std::vector<std::string>{"image.png"});
}

TEST_F(Cli, ExrAndPngTogether)
{
    const std::string in = boxInput();
    const std::string exr = outDir() + "/image.exr", png = outDir() + "/preview.png";
    expectSuccess(render(in, {"--png", png}, exr));
    const Image picture = readExr(exr);
    EXPECT_EQ(picture.width, kWidth);
    EXPECT_EQ(picture.height, kHeight);
    EXPECT_TRUE(allFinite(picture));
    expectPng(png, kWidth, kHeight);
    EXPECT_EQ(listFolder(outDir()), (std::vector<std::string>{"image.exr", "preview.png"}));
}

TEST_F(Cli, ExrHeaderRecordsHowItWasMade)
{
    skipWithoutSmoke();
    const std::string exr = outDir() + "/smoke.exr";
    expectSuccess(render(smokePath(), {"--step", "0.75", "--sampler", "nearest", "--quadrature", "max", "--fov", "30"},
                         exr));
    const Image picture = readExr(exr);
    EXPECT_EQ(picture.width, kWidth);
    EXPECT_EQ(picture.height, kHeight);
    EXPECT_GT(channelMean(picture, 3), 0.0) << "the smoke is in view";
    EXPECT_EQ(metadataValue(picture, "zeta:grid"), smokePath() + ":density");
    EXPECT_EQ(metadataValue(picture, "zeta:step").rfind("0.75 voxels", 0), 0u) << metadataValue(picture, "zeta:step");
    EXPECT_EQ(metadataValue(picture, "zeta:quadrature"), "max");
    EXPECT_EQ(metadataValue(picture, "zeta:sampler"), "nearest");
    const std::string camera = metadataValue(picture, "zeta:camera");
    EXPECT_EQ(camera.rfind("perspective", 0), 0u) << camera;
    EXPECT_NE(camera.find("fov=30"), std::string::npos) << camera;
    EXPECT_EQ(tempFilesIn(outDir()), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------
// zeta diff: the command that shows sparse and dense agree

TEST_F(Cli, DiffShowsSparseAndDenseAgree)
{
    skipWithoutSmoke();
    for (const char* sampler : {"trilinear", "nearest"}) {
        SCOPED_TRACE(sampler);
        const std::string sparse = outDir() + "/sparse.exr", dense = outDir() + "/dense.exr";
        expectSuccess(render(smokePath(), {"--sampler", sampler}, sparse));
        expectSuccess(render(smokePath(), {"--sampler", sampler, "--dense"}, dense));
        const RunResult r = runZeta({"diff", sparse, dense, "--tolerance", "1e-6"});
        expectSuccess(r);
        EXPECT_NE(r.out.find("within tolerance"), std::string::npos) << r;
    }
}

TEST_F(Cli, DiffExitsOneBeyondTolerance)
{
    skipWithoutSmoke();
    const std::string a = outDir() + "/a.exr", b = outDir() + "/b.exr";
    expectSuccess(render(smokePath(), {}, a));
    expectSuccess(render(smokePath(), {"--sampler", "nearest"}, b));
    const RunResult r = runZeta({"diff", a, b, "--tolerance", "1e-6"});
    EXPECT_EQ(r.exitCode, 1) << r;
    EXPECT_NE(r.out.find("exceeds tolerance"), std::string::npos) << r;
}

TEST_F(Cli, DiffRefusesMissingAndMismatchedImages)
{
    const std::string in = boxInput();
    const std::string small = outDir() + "/small.exr", large = outDir() + "/large.exr";
    expectSuccess(render(in, {}, small));
    expectSuccess(render(in, {"--res", "40x30"}, large));
    expectRefusal(runZeta({"diff", small, outDir() + "/none.exr"}), "none.exr: cannot read EXR");
    expectRefusal(runZeta({"diff", small, large}), "is 32x24");
    expectRefusal(runZeta({"diff", small, small, "--tolerance", "-1"}), "--tolerance -1");
}

// ---------------------------------------------------------------------------------------
// zeta study: every rule, step and opacity mode timed and compared with the reference

/// `study INPUT --out DIR --res 16x12 --steps 1,0.5 --repeats 1 --tolerances 1e-2,1e-3 EXTRA...`
/// (without the defaults EXTRA sets): a study of a few seconds.
std::vector<std::string>
tinyStudy(const std::string& input, const std::string& out, const std::vector<std::string>& extra = {})
{
    std::vector<std::string> args{"study", input, "--out", out};
    for (const auto& [option, value] : {std::pair{"--res", "16x12"}, {"--steps", "1,0.5"}, {"--repeats", "1"},
                                        {"--tolerances", "1e-2,1e-3"}}) {
        if (std::find(extra.begin(), extra.end(), option) != extra.end()) continue;
        args.push_back(option);
        args.push_back(value);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

/// Runs of a trilinear study with two steps: 3 rules x (2 steps x 2 opacity modes + the other table sizes).
const std::size_t kTinyStudyRuns = 3 * (2 * 2 + StudyPlan{}.finestStepTableSizes.size());
/// Tolerances tinyStudy() asks for.
constexpr std::size_t kTinyStudyTolerances = 2;

TEST_F(Cli, StudyWritesCsvTableAndPlot)
{
    const std::string dir = outDir() + "/study/nested";  // created, parents included
    const RunResult r = runZeta(tinyStudy(boxInput(), dir));
    expectSuccess(r);
    std::ifstream in(dir + "/study.csv");
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), kTinyStudyRuns + 1) << r;
    EXPECT_EQ(lines[0].rfind("rule,zeta,table_size,step_voxels,samples,median_seconds,rmse,max_error", 0), 0u)
        << lines[0];
    EXPECT_EQ(lines[1].rfind("riemann,table,4096,1,", 0), 0u) << lines[1];
    EXPECT_NE(r.out.find("| rule | zeta | table | shadows | step (voxels) |"), std::string::npos) << r;
    EXPECT_GE(std::count(r.out.begin(), r.out.end(), '\n'), std::ptrdiff_t(kTinyStudyRuns + 2)) << "a table row a run\n" << r;

    std::ifstream toleranceIn(dir + "/tolerance.csv");
    std::vector<std::string> toleranceLines;
    for (std::string l; std::getline(toleranceIn, l);) toleranceLines.push_back(l);
    ASSERT_EQ(toleranceLines.size(), kTinyStudyTolerances + 1) << r;
    EXPECT_EQ(toleranceLines[0], "tolerance,step_voxels,estimated_max_error,max_error,rmse,seconds,renders");
    EXPECT_EQ(toleranceLines[1].rfind("0.01,", 0), 0u) << toleranceLines[1];
    EXPECT_EQ(toleranceLines[2].rfind("0.001,", 0), 0u) << toleranceLines[2];
    EXPECT_NE(r.out.find("| tolerance | step (voxels) | estimated max error |"), std::string::npos) << r;

    // The plots need python3 with matplotlib; without it the CSVs still come, with a warning.
    for (const std::string& png : {dir + "/study.png", dir + "/tolerance.png"}) {
        if (fs::exists(png)) {
            const std::vector<char> bytes = readBytes(png);
            ASSERT_GT(bytes.size(), kPngSignature.size());
            for (std::size_t k = 0; k < kPngSignature.size(); ++k) EXPECT_EQ(std::uint8_t(bytes[k]), kPngSignature[k]);
            EXPECT_EQ(r.err.find("no plot"), std::string::npos) << r;
        } else {
            EXPECT_NE(r.err.find("zeta: warning: no plot:"), std::string::npos) << r;
            EXPECT_NE(r.err.find("install python3-matplotlib"), std::string::npos)
                << "only a missing python3 or matplotlib may leave out the plot\n" << r;
        }
    }
    EXPECT_EQ(tempFilesIn(dir), std::vector<std::string>{});
}

TEST_F(Cli, StudyWithNearestAddsTheExactRule)
{
    const RunResult r = runZeta(tinyStudy(boxInput(), outDir(), {"--sampler", "nearest"}));
    expectSuccess(r);
    std::ifstream in(outDir() + "/study.csv");
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), kTinyStudyRuns + 2) << r;
    EXPECT_EQ(lines.back().rfind("exact,exact,,,", 0), 0u) << lines.back();
}

TEST_F(Cli, StudyRefusesBadOptionsAndWritesNothing)
{
    const std::string in = boxInput();
    const std::string dir = outDir() + "/study";
    expectRefusal(runZeta(tinyStudy(in, dir, {"--repeats", "0"})), "--repeats 0");
    expectRefusal(runZeta(tinyStudy(in, dir, {"--steps", "1,x"})), "--steps '1,x'");
    expectRefusal(runZeta(tinyStudy(in, dir, {"--steps", "0.5,0"})), "--steps: 0 is not a step");
    expectRefusal(runZeta(tinyStudy(in, dir, {"--tolerances", "1e-3,-1"})), "--tolerances: -1 is not a tolerance");
    expectRefusal(runZeta(tinyStudy(in, dir, {"--res", "0x12"})), "--res");
    expectRefusal(runZeta(tinyStudy(in, dir, {"--quadrature", "max"})), "--quadrature");
    expectRefusal(runZeta(tinyStudy(inDir() + "/missing.vdb", dir)), "missing.vdb");
    expectRefusal(runZeta({"study", in}), "--out");
    expectOutputEmpty();

    const std::string file = outDir() + "/taken";
    writeBytes(file, {'x'});
    expectRefusal(runZeta(tinyStudy(in, file)), "taken: is a file, not a folder");
    EXPECT_EQ(readBytes(file), std::vector<char>{'x'});
}

TEST_F(Cli, StudyHelpListsSceneAndStudyOptions)
{
    const RunResult r = runZeta({"study", "--help"});
    expectSuccess(r);
    for (const char* option : {"--out", "--repeats", "--steps", "--tolerances", "--res", "--eye", "--lookat", "--up", "--fov", "--ortho",
                               "--extinction", "--emission", "--background", "--sampler", "--grid", "--threads",
                               "--from-level-set", "--sanitize", "320x240"}) {
        EXPECT_NE(r.out.find(option), std::string::npos) << "help lacks " << option << "\n" << r;
    }
}

} // namespace cli_test
} // namespace zeta::test
