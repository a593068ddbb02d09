/// @file path_majorants_test.cpp
/// @brief What --integrator path promises beside its expectation: majorants that bound every
/// sample on real files, bit-identical images at any thread count, crop and path (sparse or
/// dense), a tolerance that every pixel meets, kernels that run only the effects present, and
/// refusals of what it does not do, by name.

#include "render/renderer.h"
#include "support/input_error.h"
#include "support/test_volumes.h"
#include "vdb/majorant_grid.h"
#include "vdb/samplers.h"

#include <gtest/gtest.h>

#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <random>
#include <string>

namespace zeta {
namespace path_majorants_test {

using openvdb::Vec3d;

/// A real file's scene: the density (a level set as its fog) with scattering and a light.
VolumeScene
realScene(const std::string& file, bool fromLevelSet)
{
    test::initOpenVdb();
    Scene s;
    s.volume.file = file;
    s.volume.fromLevelSet = fromLevelSet;
    s.medium.sigmaA = Vec3d(0.1);
    s.medium.sigmaS = Vec3d(1.5);
    s.medium.source = Vec3d(0.0);
    Light sun;
    sun.direction = Vec3d(1.0, 1.0, 0.3);
    sun.intensity = 4.0;
    s.lights = {sun};
    return VolumeScene::load(s);
}

RenderSettings
pathSettings(int width, int height)
{
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.integrator = Integrator::Path;
    s.path.spp = 4;
    s.background = Vec3d(0.3);
    return s;
}

const std::string kShared = ZETA_SHARED_ASSETS;

TEST(PathMajorants, EveryDensitySampleOfEveryPathIsWithinItsMajorantOnRealFiles)
{
    const std::pair<std::string, bool> files[] = {{std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false},
                                                  {kShared + "/usd_density_heat.vdb", false},
                                                  {kShared + "/sphere_levelset.vdb", true},
                                                  {kShared + "/cube_levelset.vdb", true}};
    for (const auto& [file, levelSet] : files) {
        const VolumeScene scene = realScene(file, levelSet);
        for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
            RenderSettings s = pathSettings(32, 24);
            s.path.spp = 32;
            s.sampler = sampler;
            const RenderResult r = render(scene, s);
            EXPECT_GT(r.stats.samples, 10000u) << file;
            EXPECT_GT(r.stats.shadowSamples, 10000u) << file;
            EXPECT_EQ(r.stats.majorantViolations, 0u) << file << " " << nameOf(sampler);
        }
    }
}

/// Points drawn over the whole box, near leaf faces too: the cube's rate over sigma bounds
/// the trilinear and the nearest sample there, and is within the cube's true maximum.
TEST(PathMajorants, TheGridBoundsBothSamplersEverywhereInTheBoxOfARealFile)
{
    const VolumeScene scene = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    const openvdb::FloatGrid& grid = scene.density.grid();
    const openvdb::CoordBBox voxels = scene.valueVoxels();
    openvdb::BBoxd box(voxels.min().asVec3d() - Vec3d(1.0), voxels.max().asVec3d() + Vec3d(1.0));
    constexpr double kSigma = 2.5;
    const MajorantGrid majorants(grid.tree(), kSigma, box);
    const MajorantView view = majorants.view();
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> acc(grid.tree());
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int tight = 0;
    for (int n = 0; n < 200000; ++n) {
        const Vec3d p(box.min()[0] + u(random) * box.extents()[0], box.min()[1] + u(random) * box.extents()[1],
                      box.min()[2] + u(random) * box.extents()[2]);
        const double rate = view.rateAt(p);
        const double trilinear = openvdb::tools::BoxSampler::sample(acc, p);
        const double nearest = acc.getValue(openvdb::Coord::round(p));
        ASSERT_LE(kSigma * trilinear, rate + 1e-9) << p;
        ASSERT_LE(kSigma * nearest, rate + 1e-9) << p;
        tight += rate > 0.0 && kSigma * trilinear > 0.25 * rate ? 1 : 0;
    }
    // Bounds, and useful ones: many samples are within 4x of their cube's rate.
    EXPECT_GT(tight, 5000);
    EXPECT_EQ(majorants.blockSize(), 8);
}

TEST(PathMajorants, ImagesAreBitIdenticalAtAnyThreadCountAcrossCropsAndOnTheDensePath)
{
    const VolumeScene scene = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    RenderSettings s = pathSettings(24, 18);
    s.aovs = {"variance", "scatter", "transmittance", "samples"};
    s.threads = 1;
    const RenderResult one = render(scene, s);
    s.threads = 2;
    const RenderResult two = render(scene, s);
    s.dense = true;
    const RenderResult dense = render(scene, s);
    s.dense = false;
    s.crop = PixelRect{5, 3, 17, 11};
    const RenderResult crop = render(scene, s);
    for (int j = 0; j < 18; ++j) {
        for (int i = 0; i < 24; ++i) {
            for (int ch = 0; ch < 4; ++ch) {
                ASSERT_EQ(one.image.pixel(i, j)[ch], two.image.pixel(i, j)[ch]) << i << "," << j;
                ASSERT_EQ(one.image.pixel(i, j)[ch], dense.image.pixel(i, j)[ch]) << i << "," << j;
                const PixelRect& w = crop.image.window;
                if (i >= w.x0 && i < w.x1 && j >= w.y0 && j < w.y1) ASSERT_EQ(one.image.pixel(i, j)[ch], crop.image.pixel(i, j)[ch]);
            }
        }
    }
    EXPECT_EQ(one.image.layers, two.image.layers);
    s.crop.reset();
    s.seed = 1;
    EXPECT_NE(render(scene, s).image.rgba, one.image.rgba) << "the seed must change the streams";
}

TEST(PathMajorants, ATolerancePutsEveryPixelsStandardErrorWithinIt)
{
    const VolumeScene scene = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    RenderSettings s = pathSettings(16, 12);
    s.aovs = {"variance"};
    s.path.spp = 8;
    s.path.tolerance = 0.01;
    const RenderResult r = render(scene, s);
    EXPECT_EQ(r.stats.pixelsAboveTolerance, 0u);
    std::uint64_t fixed = std::uint64_t(s.width) * s.height * s.path.spp;
    EXPECT_GT(r.stats.rays, fixed) << "some pixels must have taken more paths";
    for (const char* name : {"variance.R", "variance.G", "variance.B"}) {
        for (const auto& [n, values] : r.image.layers) {
            if (n != name) continue;
            for (const float v : values) EXPECT_LE(std::sqrt(v), 0.01 * (1.0 + 1e-6));
        }
    }
}

TEST(PathMajorants, AScatteringFreeMediumTracesNoShadowRayAndADarkOneNoNextEvent)
{
    const VolumeScene lit = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    VolumeScene absorbing = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    absorbing.medium.sigmaS = Vec3d(0.0);
    const RenderResult a = render(absorbing, pathSettings(16, 12));
    EXPECT_EQ(a.stats.shadowSamples, 0u);
    EXPECT_EQ(a.stats.scatterings, 0u);
    EXPECT_GT(a.stats.samples, 0u);
    VolumeScene unlit = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    unlit.lights.clear();
    const RenderResult u = render(unlit, pathSettings(16, 12));
    EXPECT_EQ(u.stats.shadowSamples, 0u);
    EXPECT_GT(u.stats.scatterings, 0u);
    EXPECT_GT(render(lit, pathSettings(16, 12)).stats.shadowSamples, 0u);
}

TEST(PathMajorants, WhatPathTracingDoesNotDoIsRefusedByName)
{
    VolumeScene scene = realScene(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", false);
    const auto refusal = [&](const RenderSettings& s) { return test::inputErrorOf([&] { render(scene, s); }); };
    RenderSettings s = pathSettings(8, 6);
    s.deep = true;
    EXPECT_NE(refusal(s).find("--integrator path with --deep"), std::string::npos);
    s = pathSettings(8, 6);
    s.aovs = {"depth"};
    EXPECT_NE(refusal(s).find("--aov depth"), std::string::npos);
    s = pathSettings(8, 6);
    s.shadows = ShadowMode::Cache;
    EXPECT_NE(refusal(s).find("--shadows cache"), std::string::npos);
    s = pathSettings(8, 6);
    s.motion.enabled = true;
    EXPECT_NE(refusal(s).find("--motion-blur"), std::string::npos);
    s = pathSettings(8, 6);
    s.integrator = Integrator::March;
    s.aovs = {"variance"};
    EXPECT_NE(refusal(s).find("--aov variance"), std::string::npos);
    s = pathSettings(8, 6);
    s.path.spp = 0;
    EXPECT_NE(refusal(s).find("--spp 0"), std::string::npos);
    s = pathSettings(8, 6);
    s.path.maxBounces = -1;
    EXPECT_NE(refusal(s).find("--max-bounces -1"), std::string::npos);
    scene.medium.sigmaS = Vec3d(1.5, 1.0, 0.5);
    EXPECT_NE(refusal(pathSettings(8, 6)).find("differs between R, G and B"), std::string::npos);
}

} // namespace path_majorants_test
} // namespace zeta
