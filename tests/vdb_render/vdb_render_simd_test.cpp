/// Every SIMD form of the vdb_render model (shadow rays in packets, primary samples in lanes)
/// renders the scalar path's image, with the same primary and shadow samples, on the parity
/// scenes' volumes, on tiles, on axis-aligned and grazing lights, and without a cutoff.

#include "support/simd_forms.h"
#include "support/test_volumes.h"
#include "vdb_render/vdb_render_model.h"
#include "zeta/image_difference.h"

#include <gtest/gtest.h>

#include <string>

namespace zeta {
namespace vdb_render_simd_test {

using openvdb::Vec3d;

/// The agreement the project promises between a SIMD form and the scalar path (measured: 0).
constexpr double kSimdTolerance = 1e-6;
/// A scene must show the volume: this much mean alpha at least.
constexpr double kMinMeanAlpha = 0.02;

/// Renders @a grid with the scalar path and each form; expects the same image and counts.
void
expectFormsMatchScalar(const openvdb::FloatGrid& grid, VdbRenderSettings s, const std::string& what)
{
    s.simd = SimdMode::Off;
    RenderStats scalarStats;
    const Image scalar = renderVdbRenderModel(grid, s, &scalarStats);
    EXPECT_GT(channelMean(scalar, 3), kMinMeanAlpha) << what << " renders nearly empty";
    EXPECT_GT(scalarStats.shadowSamples, 0u) << what;
    for (const SimdMode form : test::simdFormsOfThisCpu()) {
        s.simd = form;
        RenderStats stats;
        const Image image = renderVdbRenderModel(grid, s, &stats);
        const ImageDifference d = compareImages(image, scalar);
        EXPECT_LE(d.maxAbs, kSimdTolerance) << what << " (" << nameOf(form) << "): " << d.describe();
        EXPECT_EQ(stats.samples, scalarStats.samples) << what << " (" << nameOf(form) << ")";
        EXPECT_EQ(stats.shadowSamples, scalarStats.shadowSamples) << what << " (" << nameOf(form) << ")";
        EXPECT_EQ(stats.terminated, scalarStats.terminated) << what << " (" << nameOf(form) << ")";
    }
}

VdbRenderSettings
small(const Vec3d& eye, const Vec3d& target)
{
    VdbRenderSettings s;
    s.width = 96;
    s.height = 72;
    s.threads = 2;
    s.translate = eye;
    s.lookat = target;
    return s;
}

/// smoke1 as vdb_render reads it (half floats widened), or null where the shared assets are missing.
openvdb::FloatGrid::Ptr
smoke()
{
    const openvdb::GridPtrVec grids = test::readVdbIfThere(std::string(ZETA_SHARED_ASSETS) + "/smoke1.vdb");
    return grids.empty() ? nullptr : openvdb::gridPtrCast<openvdb::FloatGrid>(grids.front());
}

/// A tile of 128^3 voxels (density 0.4) inside leaves at two opposite corners, and a fog
/// sphere touching the tile: uniform tile blocks, tile blocks beside leaves, and leaves.
openvdb::FloatGrid::Ptr
tilesAndLeaves()
{
    test::initOpenVdb();
    auto grid = test::fogSphere(12.0f, openvdb::Vec3f(140.0f, 64.0f, 64.0f));
    grid->tree().addTile(2, openvdb::Coord(0), 0.4f, true);
    grid->tree().setValueOn(openvdb::Coord(-9, -9, -9), 0.3f);
    grid->tree().setValueOn(openvdb::Coord(150, 140, 140), 0.3f);
    return grid;
}

TEST(VdbRenderSimd, Smoke1DefaultsRenderTheScalarImage)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const auto grid = smoke();
    if (!grid) GTEST_SKIP() << "smoke1.vdb not found";
    expectFormsMatchScalar(*grid, small(Vec3d(0.0, 40.0, 250.0), Vec3d(0.0, 40.0, 0.0)), "smoke1 defaults");
}

TEST(VdbRenderSimd, Smoke1WithoutCutoffRendersTheScalarImage)
{
    // No cutoff: no shadow ray stops on its depth (the limit is infinite) and every thin
    // sample counts; a finer shadow step and a stronger gain.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const auto grid = smoke();
    if (!grid) GTEST_SKIP() << "smoke1.vdb not found";
    VdbRenderSettings s = small(Vec3d(-60.0, 80.0, 200.0), Vec3d(-7.4, 40.5, 0.5));
    s.width = 48;
    s.height = 36;
    s.cutoff = 0.0;
    s.gain = 0.5;
    s.step = 0.5;
    s.shadowStep = 1.0;
    s.lightDir = Vec3d(-0.4, 0.9, 0.5);
    expectFormsMatchScalar(*grid, s, "smoke1 without cutoff");
}

TEST(VdbRenderSimd, ChromaticExtinctionSamplesInLanesAndShadowsOneRayAtATime)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const auto grid = smoke();
    if (!grid) GTEST_SKIP() << "smoke1.vdb not found";
    VdbRenderSettings s = small(Vec3d(0.0, 40.0, 250.0), Vec3d(0.0, 40.0, 0.0));
    s.absorb = Vec3d(0.3, 0.1, 0.05);
    s.scatter = Vec3d(0.8, 1.5, 2.5);
    expectFormsMatchScalar(*grid, s, "smoke1 chromatic");
}

TEST(VdbRenderSimd, TilesRenderTheScalarImageUnderAxisAlignedAndGrazingLights)
{
    // Lights along +-0 axes (zero direction components) and nearly along a face of the tile.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const auto grid = tilesAndLeaves();
    for (const Vec3d& light : {Vec3d(1.0, 0.0, 0.0), Vec3d(0.0, -0.0, -1.0), Vec3d(1.0, 1e-9, 0.3), Vec3d(0.3, 0.3, 0.0)}) {
        VdbRenderSettings s = small(Vec3d(300.0, 250.0, 400.0), Vec3d(64.0, 64.0, 64.0));
        s.lightDir = light;
        expectFormsMatchScalar(*grid, s, "tiles, light " + std::to_string(light[0]) + "," +
                                             std::to_string(light[1]) + "," + std::to_string(light[2]));
    }
}

TEST(VdbRenderSimd, OneThreadAndTwoRenderTheSameImage)
{
    // Bricks fill as rays reach them, so with two threads a lane finds a brick the other
    // thread is filling (blocked, sampled through the tree) or has filled: the image holds.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const auto grid = tilesAndLeaves();
    VdbRenderSettings s = small(Vec3d(-200.0, 100.0, 300.0), Vec3d(64.0, 64.0, 64.0));
    s.threads = 1;
    const Image one = renderVdbRenderModel(*grid, s);
    s.threads = 2;
    const ImageDifference d = compareImages(renderVdbRenderModel(*grid, s), one);
    EXPECT_EQ(d.maxAbs, 0.0) << d.describe();
}

} // namespace vdb_render_simd_test
} // namespace zeta
