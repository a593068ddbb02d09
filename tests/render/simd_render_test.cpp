/// Every SIMD form renders the scalar path's image (to 1e-6 per channel, every pixel) of every
/// bundled scene and every real file; the telescoped kernel renders the product/sum's.

#include "simd/simd_level.h"
#include "support/simd_forms.h"
#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/render_job.h"
#include "zeta/scene_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace zeta {
namespace simd_render_test {

/// The agreement the project promises between a SIMD form and the scalar path.
constexpr double kSimdTolerance = 1e-6;
/// Between the telescoped kernel and the product/sum with the exact zeta: float rounding.
constexpr double kTelescopedTolerance = 1e-6;


/// The scene files under assets/scenes/, rendered small.
std::vector<std::string>
bundledScenes()
{
    std::vector<std::string> paths;
    for (const auto& e : std::filesystem::directory_iterator(std::string(ZETA_REPO_ASSETS) + "/scenes")) {
        if (e.path().extension() == ".json") paths.push_back(e.path().string());
    }
    std::sort(paths.begin(), paths.end());
    return paths;
}

/// Renders @a job with each form and the scalar path; expects the same image, and where
/// @a kernel is given, that kernel ("KERNEL, scalar" and "KERNEL, FORM").
void
expectFormsMatchScalar(RenderJob job, const std::string& what, const std::string& kernel = "")
{
    job.scene.settings.simd = SimdMode::Off;
    const RenderOutput scalar = render(job);
    EXPECT_GT(channelMean(scalar.image, 3), 1e-4) << what << " renders empty";
    if (!kernel.empty()) EXPECT_EQ(scalar.stats.kernel, kernel + ", scalar") << what;
    for (const SimdMode form : test::simdFormsOfThisCpu()) {
        job.scene.settings.simd = form;
        const RenderOutput simd = render(job);
        const auto d = compareImages(simd.image, scalar.image);
        EXPECT_LE(d.maxAbs, kSimdTolerance) << what << " (" << nameOf(form) << "): " << d.describe();
        EXPECT_EQ(simd.stats.samples, scalar.stats.samples) << what << " (" << nameOf(form) << ")";
        if (!kernel.empty()) EXPECT_EQ(simd.stats.kernel, kernel + ", " + std::string(nameOf(form))) << what;
    }
}

TEST(SimdRender, EveryFormRendersTheScalarImageOfEveryBundledScene)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const std::vector<std::string> scenes = bundledScenes();
    ASSERT_GE(scenes.size(), 4u);
    for (const std::string& path : scenes) {
        RenderJob job;
        job.scene = loadSceneFile(path);
        if (!std::filesystem::exists(job.scene.volume.file)) {
            ADD_FAILURE() << path << ": its volume " << job.scene.volume.file << " is missing";
            continue;
        }
        job.scene.settings.width = 96;
        job.scene.settings.height = 72;
        expectFormsMatchScalar(job, path);
    }
}

class SimdRealFile : public ::testing::TestWithParam<std::string> {
protected:
    /// The parameter's file rendered small (a level set as fog).
    RenderJob job() const
    {
        RenderJob job;
        job.scene.volume.file = std::string(ZETA_SHARED_ASSETS) + "/" + GetParam();
        job.scene.volume.fromLevelSet = GetParam().find("levelset") != std::string::npos;
        job.scene.settings.width = 96;
        job.scene.settings.height = 72;
        return job;
    }
};

TEST_P(SimdRealFile, EveryFormRendersTheScalarImage)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    RenderJob job = this->job();
    if (!std::filesystem::exists(job.scene.volume.file)) GTEST_SKIP() << job.scene.volume.file << " not found";
    expectFormsMatchScalar(job, GetParam() + ", emission-absorption");
    job.scene.medium.source = openvdb::Vec3d(0.0);
    job.scene.settings.background = openvdb::Vec3d(0.2, 0.5, 1.0);
    expectFormsMatchScalar(job, GetParam() + ", absorption over a background");
}

TEST_P(SimdRealFile, EveryFormRendersTheScalarImageOfAnEmittingMedium)
{
    // The product/sum kernel in SIMD (emission_run_kernel.h): the density emitting through a
    // table that is not linear (its blackbody), and Max's rule with a constant source.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    RenderJob job = this->job();
    if (!std::filesystem::exists(job.scene.volume.file)) GTEST_SKIP() << job.scene.volume.file << " not found";
    if (!job.scene.volume.fromLevelSet) {
        RenderJob hot = job;
        hot.scene.volume.temperature = hot.scene.volume.density = "density";
        hot.scene.medium.blackbody = BlackbodyMapping{2500.0, 800.0, 2.0, false};
        expectFormsMatchScalar(hot, GetParam() + ", the density's blackbody", "product/sum");
    }
    job.scene.settings.quadrature = Quadrature::Max;
    expectFormsMatchScalar(job, GetParam() + ", Max's rule", "product/sum");
}

INSTANTIATE_TEST_SUITE_P(SharedAssets, SimdRealFile,
                         ::testing::Values("smoke1.vdb", "sphere_levelset.vdb", "cube_levelset.vdb",
                                           "usd_density_heat.vdb"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

/// The density and heat file with the heat emitting, as RenderJob reads it.
RenderJob
heatEmitting(const std::string& path)
{
    RenderJob job;
    job.scene.volume.file = path;
    job.scene.volume.density = "density";
    job.scene.volume.emission = "heat";
    job.scene.medium.emissionScale = 2.0;
    job.scene.medium.emissionColor = openvdb::Vec3d(1.0, 0.6, 0.3);
    job.scene.settings.width = 96;
    job.scene.settings.height = 72;
    return job;
}

TEST(SimdRender, EveryFormRendersTheScalarImageOfAFieldEmitting)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/usd_density_heat.vdb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    RenderJob job = heatEmitting(path);
    expectFormsMatchScalar(job, "the heat emitting", "product/sum");
    job.scene.medium.source = openvdb::Vec3d(0.3, 0.2, 0.1);
    job.scene.ambient = openvdb::Vec3d(0.1);
    job.scene.medium.sigmaS = openvdb::Vec3d(0.5);
    expectFormsMatchScalar(job, "the heat emitting, a constant source and an ambient", "product/sum");
    job.scene.volume.emission.reset();
    job.scene.volume.temperature = "heat";
    job.scene.medium.blackbody = BlackbodyMapping{3000.0, 500.0, 300.0, false};
    expectFormsMatchScalar(job, "the heat's blackbody", "product/sum");
}

TEST(SimdRender, EmittingRunsWithThickStepsOrNoEarlyTerminationMatchTheScalarImage)
{
    // Thick steps (x >= ln 2) leave the opacity table: their groups take the scalar medium.
    // Without early termination T sinks to the flush threshold inside groups.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/usd_density_heat.vdb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    RenderJob job = heatEmitting(path);
    job.scene.medium.sigmaA = openvdb::Vec3d(40.0);
    expectFormsMatchScalar(job, "thick steps", "product/sum");
    job.scene.settings.minTransmittance = 0.0;
    expectFormsMatchScalar(job, "thick steps, no early termination", "product/sum");
    job.scene.medium.sigmaA = openvdb::Vec3d(1.0);
    expectFormsMatchScalar(job, "no early termination", "product/sum");
}

TEST(SimdRender, TheWidestFormRunsTheTelescopedKernelOnSmoke)
{
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    RenderJob job;
    job.scene.volume.file = std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb";
    job.scene.settings.width = 32;
    job.scene.settings.height = 24;
    const RenderOutput out = render(job);
    EXPECT_EQ(out.stats.kernel, "optical depth (telescoped), " + std::string(nameOf(resolveSimd(SimdMode::Auto))));
}

TEST(TelescopedKernel, RendersTheProductSumImage)
{
    // The AOVs keep the product/sum kernel (they need T sample by sample): the same scene with
    // and without them, grey and chromatic, with a source, an ambient and a background.
    RenderJob job;
    job.scene.volume.file = std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb";
    job.scene.settings.width = 96;
    job.scene.settings.height = 72;
    job.scene.settings.zeta = ZetaMode::Exact;
    job.scene.settings.background = openvdb::Vec3d(0.1, 0.2, 0.4);
    auto compare = [&](const std::string& what) {
        job.scene.settings.aovs.clear();
        const RenderOutput telescoped = render(job);
        job.scene.settings.aovs = {"transmittance"};
        const RenderOutput product = render(job);
        ASSERT_EQ(telescoped.stats.kernel.rfind("optical depth (telescoped)", 0), 0u) << what;
        ASSERT_EQ(product.stats.kernel, "product/sum, scalar") << what;
        Image rgba = product.image;
        rgba.layers.clear();
        const auto d = compareImages(telescoped.image, rgba);
        EXPECT_LE(d.maxAbs, kTelescopedTolerance) << what << ": " << d.describe();
        EXPECT_EQ(telescoped.stats.samples, product.stats.samples) << what;
        EXPECT_EQ(telescoped.stats.terminated, product.stats.terminated) << what;
        EXPECT_GT(channelMean(product.image, 3), 1e-3) << what << " renders empty";
    };
    compare("grey, constant source");
    job.scene.medium.source = openvdb::Vec3d(0.0);
    compare("grey, absorption only");
    job.scene.medium.sigmaA = openvdb::Vec3d(0.5, 1.0, 2.0);
    job.scene.medium.source = openvdb::Vec3d(1.0, 0.5, 0.25);
    compare("chromatic, constant source");
    job.scene.settings.minTransmittance = 0.0;
    compare("chromatic, no early termination");
    // The density emitting in proportion to itself: its source j / sigma_t is a constant.
    job.scene.settings.minTransmittance = 1e-6;
    job.scene.volume.density = "density";
    job.scene.volume.emission = "density";
    job.scene.medium.emissionScale = 0.7;
    job.scene.medium.emissionColor = openvdb::Vec3d(1.0, 0.5, 0.25);
    compare("chromatic, the density emitting, a constant source");
    job.scene.medium.sigmaA = openvdb::Vec3d(0.8, 0.0, 1.5);
    compare("the density emitting where a channel has no extinction");
    job.scene.medium.sigmaA = openvdb::Vec3d(1.2);
    job.scene.medium.source = openvdb::Vec3d(0.0);
    compare("grey, the density emitting");
}

TEST(TelescopedKernel, TakesOnlySourcesConstantAlongTheRay)
{
    RenderJob job;
    job.scene.volume.file = std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb";
    job.scene.volume.density = "density";
    job.scene.volume.emission = "density";
    job.scene.settings.width = 16;
    job.scene.settings.height = 12;
    EXPECT_EQ(render(job).stats.kernel.rfind("optical depth (telescoped)", 0), 0u) << "the density emitting";
    // The same grid read a second time is another grid: its j / sigma_t is not known constant.
    job.scene.volume.density = "";
    EXPECT_EQ(render(job).stats.kernel.rfind("product/sum", 0), 0u) << "an emission grid of its own";
}

} // namespace simd_render_test
} // namespace zeta
