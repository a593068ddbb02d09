/// @file convert_cli_test.cpp
/// @brief `zeta convert` through the real executable: a level set becomes the fog volume zeta
/// renders (interior as active tiles, full precision, the same image), and bad input is refused
/// in one line with nothing written.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace zeta::test {
namespace convert_cli_test {

namespace fs = std::filesystem;

/// A level-set sphere large enough that sdfToFogVolume fills its interior with tiles.
constexpr float kRadius = 24.0f, kVoxel = 1.0f, kHalfWidth = 3.0f;
const std::string kRes = "32x24";

class ConvertCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        const std::string root = scratchFolder();
        mIn = root + "/in";
        mOut = root + "/out";
        fs::create_directories(mIn);
        fs::create_directories(mOut);
        initOpenVdb();
        auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(kRadius, openvdb::Vec3f(0.0f),
                                                                               kVoxel, kHalfWidth);
        sphere->setName("ls_sphere");
        mLevelSet = mIn + "/sphere_levelset.vdb";
        writeVdb(mLevelSet, {sphere});
    }

    const std::string& levelSet() const { return mLevelSet; }
    const std::string& outDir() const { return mOut; }
    void expectOutputEmpty() const { EXPECT_EQ(listFolder(mOut), std::vector<std::string>{}); }

private:
    std::string mIn, mOut, mLevelSet;
};

openvdb::FloatGrid::Ptr
readOnlyGrid(const std::string& path)
{
    openvdb::io::File file(path);
    file.open();
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    EXPECT_EQ(grids->size(), 1u);
    return openvdb::gridPtrCast<openvdb::FloatGrid>(grids->front());
}

TEST_F(ConvertCli, LevelSetBecomesTheFogVolumeZetaRenders)
{
    const std::string fog = outDir() + "/sphere_fog.vdb";
    const RunResult r = runZeta({"convert", levelSet(), "--out", fog, "--from-level-set"});
    expectSuccess(r);
    EXPECT_EQ(r.err, "") << r;
    EXPECT_NE(r.out.find("zeta: wrote " + fog), std::string::npos) << r;
    EXPECT_EQ(tempFilesIn(outDir()), std::vector<std::string>{});

    const openvdb::FloatGrid::Ptr grid = readOnlyGrid(fog);
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->getName(), "ls_sphere");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_FALSE(grid->saveFloatAsHalf()) << "the fog ramp must be written in full precision";
    EXPECT_EQ(grid->background(), 0.0f);
    openvdb::Index64 tiles = 0;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
        if (it.isTileValue()) {
            ++tiles;
            EXPECT_EQ(*it, 1.0f) << "interior tiles are fully dense";
        }
        EXPECT_GE(*it, 0.0f);
        EXPECT_LE(*it, 1.0f);
    }
    EXPECT_GT(tiles, 0u) << "the interior should be active tiles";

    // Rendering the converted file is rendering the level set with --from-level-set.
    const std::string direct = outDir() + "/direct.exr", converted = outDir() + "/converted.exr";
    expectSuccess(runZeta({"render", levelSet(), "--from-level-set", "-o", direct, "--res", kRes}));
    expectSuccess(runZeta({"render", fog, "-o", converted, "--res", kRes}));
    const ImageDifference d = compareImages(readExr(direct), readExr(converted));
    ASSERT_TRUE(d.sameSize);
    EXPECT_EQ(d.maxAbs, 0.0) << "the converted volume renders differently";
}

TEST_F(ConvertCli, RefusesAnOutputThatIsNotVdb)
{
    expectRefusal(runZeta({"convert", levelSet(), "--out", outDir() + "/sphere.exr", "--from-level-set"}), ".vdb");
    expectRefusal(runZeta({"convert", levelSet(), "--out", outDir() + "/no/such/folder/sphere.vdb", "--from-level-set"}),
                  "does not exist");
    expectRefusal(runZeta({"convert", levelSet(), "--out", levelSet(), "--from-level-set"}), "input file");
    expectOutputEmpty();
}

TEST_F(ConvertCli, RefusesBadInputWritingNothing)
{
    const std::string out = outDir() + "/out.vdb";
    // A level set without --from-level-set, as zeta render refuses it.
    expectRefusal(runZeta({"convert", levelSet(), "--out", out}), "level set");
    expectRefusal(runZeta({"convert", levelSet(), "--out", out, "--from-level-set", "--grid", "nope"}), "nope");
    expectRefusal(runZeta({"convert", outDir() + "/missing.vdb", "--out", out}), "missing.vdb");
    expectRefusal(runZeta({"convert", levelSet()}), "--out");
    expectOutputEmpty();
}

} // namespace convert_cli_test
} // namespace zeta::test
