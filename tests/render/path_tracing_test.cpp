/// @file path_tracing_test.cpp
/// @brief --integrator path against what it must equal: a white furnace (albedo 1 under a
/// uniform sky is the sky, exactly), a purely absorbing medium and one bounce against the
/// march, and a homogeneous slab against an independent discrete-ordinates solver
/// (support/slab_reference.h); each within 4 sigma of the render's own variance layer.

#include "render/renderer.h"
#include "support/slab_reference.h"
#include "support/test_volumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace zeta {
namespace path_tracing_test {

using openvdb::Vec3d;

/// A path-traced image against a reference image of the same size, pixel by pixel.
struct Agreement {
    int pixels = 0, outside = 0;  ///< pixel channels compared; of which beyond 4 sigma + the slack
    /// Per channel: why not summed over R, G and B: a pixel's channels come from the same paths
    /// and are correlated, so their variances do not add.
    double sumDiff[3] = {}, sumVariance[3] = {};
    double worstZ = 0.0;
    /// The largest of the channels' mean differences in units of their standard error.
    double meanZ() const
    {
        double worst = 0.0;
        for (int ch = 0; ch < 3; ++ch) {
            if (sumVariance[ch] > 0.0) worst = std::max(worst, std::abs(sumDiff[ch]) / std::sqrt(sumVariance[ch]));
        }
        return worst;
    }
};

const std::vector<float>&
layer(const RenderResult& r, const std::string& name)
{
    for (const auto& [n, values] : r.image.layers) {
        if (n == name) return values;
    }
    throw std::runtime_error("no layer " + name);
}

/// @brief Pixels thinner than this are compared in the image's mean difference only.
/// @details Why: a pixel whose light comes from rare events (a wisp of opacity 1e-3 that few
/// tentative collisions see) underestimates its own variance as much as its value; on
/// smoke_lit.json at one bounce, 128 paths, the pixels of opacity >= 0.05 are 0.04% beyond
/// 4 sigma (z's deviation 1.02), those below 0.01 up to 2,000 sigma.
constexpr double kThinOpacity = 0.05;

/// @brief Below this share of the reference's brightest value a pixel's difference is not
/// tested on its own.
/// @details Why: a pixel deep in a shadow gets its light through shadow rays that the roulette
/// lets through once in a hundred; 64 paths may bring none, and a pixel of 0 with variance 0
/// cannot be held to 4 sigma (smoke1 at 40x30: two pixels of 7e-4 and 1.6e-3, its brightest ~1).
constexpr double kFloorShare = 2e-3;

/// @a slack covers the reference's own error (a march's step), relative to the value.
Agreement
agreement(const RenderResult& path, const RenderResult& reference, double slack)
{
    Agreement a;
    const float brightest = *std::max_element(reference.image.rgba.begin(), reference.image.rgba.end());
    const double floor = kFloorShare * brightest;
    const char* names[3] = {"variance.R", "variance.G", "variance.B"};
    for (int ch = 0; ch < 3; ++ch) {
        const std::vector<float>& v = layer(path, names[ch]);
        for (int j = 0; j < path.image.height; ++j) {
            for (int i = 0; i < path.image.width; ++i) {
                const double d = double(path.image.pixel(i, j)[ch]) - reference.image.pixel(i, j)[ch];
                const double var = v[path.image.indexOf(i, j)], ref = reference.image.pixel(i, j)[ch];
                a.sumDiff[ch] += d;
                a.sumVariance[ch] += var;
                if (reference.image.pixel(i, j)[3] < kThinOpacity) continue;
                const double z = std::abs(d) / std::max(std::sqrt(var), 1e-30);
                ++a.pixels;
                a.outside += std::abs(d) > 4.0 * std::sqrt(var) + slack * std::abs(ref) + floor ? 1 : 0;
                a.worstZ = std::max(a.worstZ, std::isfinite(z) ? z : 0.0);
            }
        }
    }
    return a;
}

/// Pixels beyond 4 sigma a test allows: a Gaussian has 6e-5 of them; a pixel of few events in
/// its paths underestimates its variance, and smoke1's edges at 40x30 and 64 paths have 3 of
/// 2,400 channel values at 4.1 sigma. A bias shows in the image's mean difference instead.
constexpr double kOutsideShare = 0.005;

void
expectAgreement(const Agreement& a, const std::string& what)
{
    EXPECT_LE(a.outside, int(kOutsideShare * a.pixels) + 1) << what << ": worst |z| " << a.worstZ;
    EXPECT_LT(a.meanZ(), 4.0) << what << ": mean differences " << a.sumDiff[0] << " " << a.sumDiff[1] << " "
                              << a.sumDiff[2];
}

/// An orthographic view down -z of a box [0, 15]^3 (index = world), 12 x 12 pixels.
RenderSettings
lookingDown(int pixels = 12)
{
    RenderSettings s;
    s.width = s.height = pixels;
    s.camera.orthoWidth = 20.0;
    s.camera.eye = Vec3d(7.5, 7.5, 60.0);
    s.camera.lookat = Vec3d(7.5, 7.5, 7.5);
    s.integrator = Integrator::Path;
    s.aovs = {"variance"};
    return s;
}

TEST(PathTracing, AWhiteFurnaceIsTheSkyInEveryPixelForAnyDensityAndAnisotropy)
{
    test::initOpenVdb();
    for (const float density : {0.05f, 1.0f, 4.0f}) {
        for (const double g : {0.0, 0.7, -0.5}) {
            VolumeScene scene{test::volumeOf(test::fogSphere(6.0f, openvdb::Vec3f(7.5f), 1.0f))};
            scene.medium.sigmaA = Vec3d(0.0);
            scene.medium.sigmaS = Vec3d(density);
            scene.medium.anisotropy = g;
            scene.medium.source = Vec3d(0.0);
            RenderSettings s = lookingDown();
            s.background = Vec3d(1.0);
            s.path.spp = 8;
            s.path.maxBounces = kMaxPathBounces;
            const RenderResult r = render(scene, s);
            EXPECT_GT(r.stats.scatterings, 0u);
            for (int j = 0; j < s.height; ++j) {
                for (int i = 0; i < s.width; ++i) {
                    // Every path of albedo 1 carries throughput 1 to the sky: 1 up to rounding.
                    for (int ch = 0; ch < 3; ++ch) {
                        ASSERT_NEAR(r.image.pixel(i, j)[ch], 1.0, 1e-6)
                            << "density " << density << " g " << g << " pixel " << i << "," << j;
                    }
                }
            }
        }
    }
}

TEST(PathTracing, AnAbsorbingFurnaceIsDarkerThanItsSkyWhereverItIsSeen)
{
    test::initOpenVdb();
    VolumeScene scene{test::volumeOf(test::fogSphere(6.0f, openvdb::Vec3f(7.5f), 1.0f))};
    scene.medium.sigmaA = Vec3d(0.1);
    scene.medium.sigmaS = Vec3d(0.9);
    scene.medium.source = Vec3d(0.0);
    RenderSettings s = lookingDown();
    s.background = Vec3d(1.0);
    s.path.spp = 64;
    const RenderResult r = render(scene, s);
    int seen = 0;
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const float* p = r.image.pixel(i, j);
            EXPECT_LE(p[0], 1.0f);
            if (p[3] > 0.5f) {
                ++seen;
                EXPECT_LT(p[0], 0.97f) << "pixel " << i << "," << j;
            }
        }
    }
    EXPECT_GT(seen, 0);
}

TEST(PathTracing, APurelyAbsorbingMediumGivesTheMarchsImage)
{
    test::initOpenVdb();
    VolumeScene scene{test::volumeOf(test::sparseIslands(7, 6, 40))};
    scene.medium.sigmaA = Vec3d(0.3);
    scene.medium.source = Vec3d(0.8, 0.5, 0.2);
    RenderSettings s = lookingDown(16);
    s.camera = CameraSettings{};
    s.background = Vec3d(0.2, 0.3, 0.4);
    // Why 256: the islands' soft edges are thin pixels whose variance 64 paths underestimate;
    // over 16 island layouts the channels' mean z reached 3.8 at 64 paths and 3.3 at 256.
    s.path.spp = 256;
    // Nearest voxels: the march's exact rule integrates them with no step error.
    s.sampler = SamplerKind::Nearest;
    const RenderResult path = render(scene, s);
    RenderSettings m = s;
    m.integrator = Integrator::March;
    m.aovs.clear();
    m.quadrature = Quadrature::Exact;
    m.zeta = ZetaMode::Exact;
    m.minTransmittance = 0.0;
    expectAgreement(agreement(path, render(scene, m), 0.0), "absorbing islands");
}

/// A lit box and its march at a fine step: the march's step error is the slack.
TEST(PathTracing, OneBounceIsTheMarchsSingleScatteringWithExactShadows)
{
    test::initOpenVdb();
    VolumeScene scene{test::volumeOf(test::fogSphere(6.0f, openvdb::Vec3f(7.5f), 1.0f))};
    scene.medium.sigmaA = Vec3d(0.05);
    scene.medium.sigmaS = Vec3d(0.4);
    scene.medium.anisotropy = 0.3;
    scene.medium.source = Vec3d(0.0);
    Light sun;
    sun.direction = Vec3d(-1.0, 1.0, 0.5);
    sun.intensity = 3.0;
    Light bulb;
    bulb.type = Light::Type::Point;
    bulb.position = Vec3d(20.0, 10.0, 15.0);
    bulb.intensity = 200.0;
    scene.lights = {sun, bulb};
    scene.ambient = Vec3d(0.1);
    RenderSettings s = lookingDown(16);
    s.path.spp = 128;
    s.path.maxBounces = 1;
    const RenderResult path = render(scene, s);
    RenderSettings m = s;
    m.integrator = Integrator::March;
    m.aovs.clear();
    m.stepVoxels = m.shadowStepVoxels = 0.1;
    m.zeta = ZetaMode::Exact;
    m.minTransmittance = 0.0;
    expectAgreement(agreement(path, render(scene, m), 2e-3), "lit sphere, one bounce");
}

TEST(PathTracing, OneBounceOnARealFileIsTheMarchsSingleScattering)
{
    test::initOpenVdb();
    Scene file;
    file.volume.file = std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb";
    file.medium.sigmaA = Vec3d(0.2);
    file.medium.sigmaS = Vec3d(2.0);
    file.medium.source = Vec3d(0.0);
    Light sun;
    sun.direction = Vec3d(-1.0, 1.0, 1.0);
    sun.intensity = 12.0;
    file.lights = {sun};
    const VolumeScene scene = VolumeScene::load(file);
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.integrator = Integrator::Path;
    s.aovs = {"variance"};
    s.path.spp = 64;
    s.path.maxBounces = 1;
    const RenderResult path = render(scene, s);
    RenderSettings m = s;
    m.integrator = Integrator::March;
    m.aovs.clear();
    m.stepVoxels = m.shadowStepVoxels = 0.125;
    m.minTransmittance = 0.0;
    expectAgreement(agreement(path, render(scene, m), 5e-3), "smoke1, one bounce");
}

/// A slab 16 voxels thick and 512 wide (tiles), seen from above through its middle under a
/// uniform sky; the sky below shines through it. Nearest voxels make it exactly homogeneous.
TEST(PathTracing, AHomogeneousSlabUnderAUniformSkyMatchesTheDiscreteOrdinatesSolution)
{
    test::initOpenVdb();
    struct Case {
        double tau0, omega, g;
    };
    for (const Case k : {Case{1.0, 0.9, 0.0}, Case{1.0, 0.9, 0.5}, Case{2.0, 0.8, 0.3}, Case{0.5, 0.95, -0.3}}) {
        constexpr double kThickness = 16.0;
        VolumeScene scene{test::volumeOf(test::tileBox(openvdb::CoordBBox({-256, -256, 0}, {255, 255, 15}), 1.0f))};
        const double sigmaT = k.tau0 / kThickness;
        scene.medium.sigmaA = Vec3d(sigmaT * (1.0 - k.omega));
        scene.medium.sigmaS = Vec3d(sigmaT * k.omega);
        scene.medium.anisotropy = k.g;
        scene.medium.source = Vec3d(0.0);
        RenderSettings s;
        s.width = s.height = 2;
        s.sampler = SamplerKind::Nearest;
        s.camera.orthoWidth = 4.0;
        s.camera.eye = Vec3d(0.0, 0.0, 100.0);
        s.camera.lookat = Vec3d(0.0, 0.0, 0.0);
        s.background = Vec3d(1.0);
        s.integrator = Integrator::Path;
        s.aovs = {"variance"};
        s.path.spp = 65536;
        s.path.maxBounces = kMaxPathBounces;
        const RenderResult r = render(scene, s);
        const double expected = test::slabTopRadiance({k.tau0, k.omega, k.g, 1.0, 1.0}, 1.0);
        double sum = 0.0, variance = 0.0;
        for (int j = 0; j < 2; ++j) {
            for (int i = 0; i < 2; ++i) {
                sum += r.image.pixel(i, j)[0];
                variance += layer(r, "variance.R")[r.image.indexOf(i, j)];
            }
        }
        const double mean = sum / 4.0, sigma = std::sqrt(variance) / 4.0;
        EXPECT_LT(sigma, 1e-3);
        EXPECT_NEAR(mean, expected, 4.0 * sigma)
            << "tau0 " << k.tau0 << " omega " << k.omega << " g " << k.g << " (sigma " << sigma << ")";
    }
}

} // namespace path_tracing_test
} // namespace zeta
