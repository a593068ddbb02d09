/// @file render_budget_test.cpp
/// @brief Limits: an image over 32768^2 pixels, a render over the machine's memory and one
/// over the sample budget are refused up front, saying why and what would fit; a ray past
/// the per-ray cap stops there and is counted.

#include "render/render_budget.h"
#include "support/test_volumes.h"
#include "zeta/render_job.h"

#include <gtest/gtest.h>

namespace zeta::test {
namespace render_budget_test {

/// The InputError render(grids, job) throws, or "" if it renders.
std::string
refusal(const openvdb::FloatGrid::Ptr& grid, const RenderJob& job)
{
    try {
        render(VolumeGrids{grid}, job);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(RenderBudget, AnImageOverThirtyTwoThousandSquaredIsRefusedWithTilesToFit)
{
    initOpenVdb();
    RenderJob job;
    job.scene.settings.width = 40000;
    job.scene.settings.height = 40000;
    const std::string why = refusal(fogSphere(4.0f, openvdb::Vec3f(0.0f), 0.5f), job);
    EXPECT_NE(why.find("--res 40000x40000"), std::string::npos) << why;
    EXPECT_NE(why.find("--tile I/2"), std::string::npos) << why;
    // A part of it is within the limit.
    job.scene.settings.crop = PixelRect{0, 0, 4, 4};
    EXPECT_EQ(refusal(fogSphere(4.0f, openvdb::Vec3f(0.0f), 0.5f), job), "");
}

TEST(RenderBudget, ADenseCopyOverTheMachinesMemoryIsRefused)
{
    initOpenVdb();
    // Two voxels 20000 apart on each axis: a dense copy of 8e12 voxels.
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().setValue(openvdb::Coord(0), 1.0f);
    grid->tree().setValue(openvdb::Coord(20000), 1.0f);
    RenderJob job;
    job.scene.settings.dense = true;
    const std::string why = refusal(grid, job);
    EXPECT_NE(why.find("dense copy"), std::string::npos) << why;
    EXPECT_NE(why.find("this machine has"), std::string::npos) << why;
    EXPECT_NE(why.find("drop --dense"), std::string::npos) << why;
    // Sparse, the same grid fits.
    job.scene.settings.dense = false;
    job.scene.settings.width = 8;
    job.scene.settings.height = 6;
    EXPECT_EQ(refusal(grid, job), "");
}

TEST(RenderBudget, TheEstimateNamesEachPartAgainstAGivenMemory)
{
    initOpenVdb();
    const VolumeScene scene = VolumeScene::emissionAbsorption(volumeOf(fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f)),
                                                              1.0, openvdb::Vec3d(1.0));
    RenderSettings s;
    const RenderBudget b = estimateBudget(scene, s, 3);
    EXPECT_EQ(b.pixels, 640u * 480u);
    EXPECT_DOUBLE_EQ(b.imageBytes, 640.0 * 480.0 * 7.0 * 4.0);
    EXPECT_GT(b.brickBytes, 0.0);
    EXPECT_NO_THROW(checkBudget(b, s, std::uint64_t(1) << 34));
    try {
        checkBudget(b, s, std::uint64_t(1) << 20);
        FAIL() << "a 1 MiB machine fitted " << b.bytes() << " bytes";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("this machine has 0.000977 GiB"), std::string::npos) << e.what();
    }
}

/// The shadow map's memory grows as 1/(step^2 shadow step): one far too fine for the machine is refused before
/// any allocation, naming the map and what would fit; the default step's estimate is near the
/// map's size (--stats: 59 MiB for smoke1 at step 0.5 and shadow step 1, 3117 leaves).
TEST(RenderBudget, AShadowMapOverTheMachinesMemoryIsRefusedWithACoarserStep)
{
    initOpenVdb();
    VolumeScene scene{volumeOf(fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f))};
    scene.medium.sigmaS = openvdb::Vec3d(1.0);
    Light sun;
    sun.direction = openvdb::Vec3d(0.0, 1.0, 0.0);
    scene.lights = {sun};
    RenderSettings s;
    s.shadows = ShadowMode::Map;
    const RenderBudget fine = estimateBudget(scene, s, 0);
    const double leaves = double(scene.density.grid().tree().leafCount());
    EXPECT_NEAR(fine.mapBytes / leaves, 512.0 * 4.0 * 1.5 * 729.0 / 512.0 * 4.0, 1.0);  // 4 nodes a voxel
    s.stepVoxels = 0.01;
    s.shadowStepVoxels = 0.01;
    const RenderBudget tiny = estimateBudget(scene, s, 0);
    try {
        checkBudget(tiny, s, std::uint64_t(1) << 34);
        FAIL() << "a 16 GiB machine fitted " << tiny.bytes() << " bytes";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("shadow maps"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("use a coarser --step or --shadows exact"), std::string::npos) << e.what();
    }
}

TEST(RenderBudget, AbsurdStepsAreRefusedWithAStepThatWouldFit)
{
    initOpenVdb();
    RenderJob job;
    job.scene.settings.stepVoxels = 1e-9;
    const std::string why = refusal(fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f), job);
    EXPECT_NE(why.find("--step 1e-09"), std::string::npos) << why;
    EXPECT_NE(why.find("times larger"), std::string::npos) << why;
}

TEST(RenderBudget, ARayPastTheCapStopsThereAndIsCounted)
{
    initOpenVdb();
    // One pixel whose ray crosses about 40 voxels at 1e-6 voxels a step: 4e7 samples.
    RenderJob job;
    job.scene.settings.width = 1;
    job.scene.settings.height = 1;
    job.scene.settings.stepVoxels = 1e-6;
    job.scene.settings.minTransmittance = 0.0;
    job.scene.medium.sigmaA = openvdb::Vec3d(1e-3);
    const RenderOutput out = render(VolumeGrids{fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f)}, job);
    EXPECT_EQ(out.stats.cappedRays, 1u);
    EXPECT_LE(out.stats.samples, std::uint64_t(kMaxRaySamples));
    EXPECT_GT(out.stats.samples, std::uint64_t(kMaxRaySamples) / 4);
}

} // namespace render_budget_test
} // namespace zeta::test
