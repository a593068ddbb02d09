/// The effects of a scene: each one against its closed form on a homogeneous box, the
/// kernel specialized for exactly the effects present (proven by the sample counts), and
/// the AOV layers consistent with the image.

#include "render/renderer.h"
#include "scene/blackbody.h"
#include "support/test_volumes.h"
#include "zeta/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace zeta {
namespace effects_test {

using openvdb::Vec3d;

/// A 16^3 box of density 1 under the nearest convention fills [-1/2, 15 1/2]^3 (world = index).
constexpr int kBoxEdge = 16;
constexpr double kBoxLow = -0.5, kBoxHigh = kBoxEdge - 0.5, kCentre = 7.5;
/// A 9 x 9 orthographic image 8 world units wide: pixel (4, 4) looks down -z through the centre.
constexpr int kPixels = 9, kCentrePixel = 4;
/// Float images: the closed forms hold to float rounding of the pixel.
constexpr double kFloatTolerance = 2e-6;

VolumeScene
boxScene()
{
    test::initOpenVdb();
    return VolumeScene{test::volumeOf(test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 1.0f))};
}

RenderSettings
orthoDown()
{
    RenderSettings s;
    s.width = s.height = kPixels;
    s.sampler = SamplerKind::Nearest;
    s.zeta = ZetaMode::Exact;
    s.minTransmittance = 0.0;
    s.camera.orthoWidth = 8.0;
    s.camera.eye = Vec3d(kCentre, kCentre, 40.0);
    s.camera.lookat = Vec3d(kCentre, kCentre, kCentre);
    s.shadowStepVoxels = 0.5;
    return s;
}

Vec3d
centrePixel(const RenderResult& r)
{
    const float* p = r.image.pixel(kCentrePixel, kCentrePixel);
    return Vec3d(p[0], p[1], p[2]);
}

const std::vector<float>&
layer(const RenderResult& r, const std::string& name)
{
    for (const auto& [n, values] : r.image.layers) {
        if (n == name) return values;
    }
    throw std::runtime_error("no layer " + name);
}

Light
lightFromAbove(double intensity)
{
    Light l;
    l.direction = Vec3d(0.0, 1.0, 0.0);
    l.intensity = intensity;
    return l;
}

TEST(Effects, AbsorptionOnlyRunsNothingElse)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.1);
    const RenderResult r = render(scene, orthoDown());
    EXPECT_EQ(r.stats.effects, "absorption");
    EXPECT_EQ(r.stats.shadowSamples, 0u);
    EXPECT_EQ(centrePixel(r), Vec3d(0.0));
    EXPECT_NEAR(r.image.pixel(kCentrePixel, kCentrePixel)[3], 1.0 - std::exp(-0.1 * kBoxEdge), kFloatTolerance);
}

TEST(Effects, LightsWithoutScatteringCastNoShadowRay)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.1);
    scene.lights = {lightFromAbove(5.0)};
    scene.ambient = Vec3d(1.0);
    const RenderResult r = render(scene, orthoDown());
    EXPECT_EQ(r.stats.effects, "absorption");
    EXPECT_EQ(r.stats.shadowSamples, 0u);
    EXPECT_EQ(centrePixel(r), Vec3d(0.0));
}

TEST(Effects, DarkLightsCastNoShadowRay)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaS = Vec3d(0.1);
    scene.lights = {lightFromAbove(0.0)};
    const RenderResult r = render(scene, orthoDown());
    EXPECT_EQ(r.stats.effects, "absorption");
    EXPECT_EQ(r.stats.shadowSamples, 0u);
}

/// Seen from the side, a ray at height y sees the light through 15.5 - y of medium at every
/// sample: the pixel is albedo * phase * L * exp(-sigma_t (15.5 - y)) * (1 - exp(-sigma_t 16)).
TEST(Effects, SingleScatteringMatchesTheClosedFormOnABox)
{
    for (const double g : {0.0, 0.5, -0.3}) {
        VolumeScene scene = boxScene();
        scene.medium.sigmaA = Vec3d(0.05);
        scene.medium.sigmaS = Vec3d(0.1);
        scene.medium.anisotropy = g;
        scene.lights = {lightFromAbove(2.0)};
        const RenderResult r = render(scene, orthoDown());
        const double sigmaT = 0.15, albedo = 0.1 / 0.15;
        const double phase = (1.0 - g * g) / (4.0 * std::numbers::pi * std::pow(1.0 + g * g, 1.5));
        const double expected = albedo * phase * 2.0 * std::exp(-sigmaT * (kBoxHigh - kCentre)) *
                                -std::expm1(-sigmaT * kBoxEdge);
        EXPECT_NEAR(centrePixel(r)[0], expected, kFloatTolerance * expected) << "g " << g;
        EXPECT_EQ(r.stats.effects, "absorption, single scattering (1 light)");
        // One shadow ray per primary sample inside the box, each of 8 / 0.5 samples.
        EXPECT_GT(r.stats.shadowSamples, r.stats.samples);
    }
}

TEST(Effects, AmbientIsAlbedoTimesAmbientUnshadowed)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.1);
    scene.medium.sigmaS = Vec3d(0.3);
    scene.ambient = Vec3d(1.0, 2.0, 4.0);
    const RenderResult r = render(scene, orthoDown());
    EXPECT_EQ(r.stats.effects, "absorption, ambient");
    EXPECT_EQ(r.stats.shadowSamples, 0u);
    const double opacity = -std::expm1(-0.4 * kBoxEdge);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centrePixel(r)[c], 0.75 * scene.ambient[c] * opacity, 1e-6);
}

/// A point light straight above at height h: L / r^2 with r from the sample to the light.
TEST(Effects, PointLightFallsOffWithTheSquareOfDistance)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaS = Vec3d(1e-4);  // thin: shadows and attenuation near 1
    scene.medium.sigmaA = Vec3d(0.0);
    RenderSettings s = orthoDown();
    Light near, far;
    near.type = far.type = Light::Type::Point;
    near.position = Vec3d(kCentre, 100.0, kCentre);
    far.position = Vec3d(kCentre, 200.0, kCentre);
    scene.lights = {near};
    const double a = centrePixel(render(scene, s))[0];
    scene.lights = {far};
    const double b = centrePixel(render(scene, s))[0];
    const double expected = std::pow((200.0 - kCentre) / (100.0 - kCentre), 2.0);
    EXPECT_NEAR(a / b, expected, 2e-3 * expected);
}

TEST(Effects, ChromaticExtinctionAttenuatesEachChannel)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.01, 0.1, 0.3);
    RenderSettings s = orthoDown();
    s.background = Vec3d(1.0);
    s.aovs = {"transmittance"};
    const RenderResult r = render(scene, s);
    EXPECT_EQ(r.stats.effects, "absorption (RGB)");
    const std::size_t pixel = kCentrePixel * kPixels + kCentrePixel;
    const char* channels[3] = {"transmittance.R", "transmittance.G", "transmittance.B"};
    for (int c = 0; c < 3; ++c) {
        const double T = std::exp(-scene.medium.sigmaA[c] * kBoxEdge);
        EXPECT_NEAR(centrePixel(r)[c], T, kFloatTolerance);
        EXPECT_NEAR(layer(r, channels[c])[pixel], T, kFloatTolerance);
    }
}

/// Emission j per world unit through an absorbing box: j / sigma (1 - exp(-sigma L)), and
/// j L where nothing absorbs.
TEST(Effects, EmissionGridMatchesTheClosedForm)
{
    for (const double sigma : {0.0, 0.2}) {
        VolumeScene scene = boxScene();
        scene.medium.sigmaA = Vec3d(sigma);
        scene.field.emplace(test::volumeOf(test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 0.5f)));
        scene.fieldRole = VolumeScene::FieldRole::Emission;
        scene.medium.emissionScale = 2.0;
        scene.medium.emissionColor = Vec3d(1.0, 0.5, 0.25);
        RenderSettings s = orthoDown();
        s.aovs = {"emission"};
        const RenderResult r = render(scene, s);
        const double j = 1.0;  // 0.5 * 2
        const double expected = sigma > 0.0 ? j / sigma * -std::expm1(-sigma * kBoxEdge) : j * kBoxEdge;
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(centrePixel(r)[c], expected * scene.medium.emissionColor[c], 1e-5 * expected) << sigma;
        }
        EXPECT_EQ(r.stats.effects, "absorption, emission (grid 'density')");
        const std::size_t pixel = kCentrePixel * kPixels + kCentrePixel;
        EXPECT_FLOAT_EQ(layer(r, "emission.R")[pixel], float(centrePixel(r)[0]));
    }
}

TEST(Effects, ZeroEmissionScaleRunsNoEmission)
{
    VolumeScene scene = boxScene();
    scene.field.emplace(test::volumeOf(test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 0.5f)));
    scene.fieldRole = VolumeScene::FieldRole::Emission;
    scene.medium.emissionScale = 0.0;
    EXPECT_EQ(render(scene, orthoDown()).stats.effects, "absorption");
}

TEST(Effects, BlackbodyEmissionHasThePlanckianColour)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.0);
    scene.field.emplace(test::volumeOf(test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 3.0f)));
    scene.fieldRole = VolumeScene::FieldRole::Temperature;
    scene.medium.blackbody = BlackbodyMapping{1000.0, 0.0, 0.5, false};  // 3000 K
    const RenderResult r = render(scene, orthoDown());
    const Vec3d expected = blackbodyRgb(3000.0) * 0.5 * double(kBoxEdge);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centrePixel(r)[c], expected[c], 1e-5 * expected[0]) << c;
    EXPECT_EQ(r.stats.effects, "absorption, emission (temperature 'density', blackbody)");
}

/// A transfer function constant over the box's density: source c and extinction s give
/// c (1 - exp(-s L)).
TEST(Effects, TransferFunctionMatchesTheClosedForm)
{
    VolumeScene scene = boxScene();
    TransferFunction tf;
    tf.color = {{0.0, Vec3d(0.0)}, {1.0, Vec3d(0.2, 0.4, 0.8)}};
    tf.extinction = {{0.0, 0.0}, {1.0, 0.25}};
    scene.transferFunction = tf;
    const RenderResult r = render(scene, orthoDown());
    EXPECT_EQ(r.stats.effects, "transfer function (extinction and source)");
    const double opacity = -std::expm1(-0.25 * kBoxEdge);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centrePixel(r)[c], tf.color[1].second[c] * opacity, 1e-6) << c;
}

TEST(Effects, TransferFunctionRefusesLights)
{
    VolumeScene scene = boxScene();
    scene.transferFunction = TransferFunction{{{0.0, Vec3d(1.0)}}, {{0.0, 1.0}}};
    scene.lights = {lightFromAbove(1.0)};
    EXPECT_THROW(render(scene, orthoDown()), InputError);
}

TEST(Effects, OtherRulesRefuseLitScenes)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaS = Vec3d(0.1);
    scene.lights = {lightFromAbove(1.0)};
    RenderSettings s = orthoDown();
    s.quadrature = Quadrature::Max;
    EXPECT_THROW(render(scene, s), InputError);
}

/// A colour grid constant at c (background c too) scales each channel of the scattered light
/// and of the emission by c.
TEST(Effects, ColourGridTintsScatteringAndEmission)
{
    const openvdb::Vec3s c(0.5f, 1.0f, 0.25f);
    auto colourOf = [&](VolumeScene& scene) {
        scene.color = openvdb::Vec3SGrid::create(c);
        scene.color->setName("Cd");
        scene.color->tree().fill(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), c, true);
    };
    VolumeScene lit = boxScene();
    lit.medium.sigmaA = Vec3d(0.05);
    lit.medium.sigmaS = Vec3d(0.1);
    lit.lights = {lightFromAbove(2.0)};
    const Vec3d plain = centrePixel(render(lit, orthoDown()));
    colourOf(lit);
    const RenderResult tinted = render(lit, orthoDown());
    EXPECT_EQ(tinted.stats.effects, "absorption, single scattering (1 light), colour grid 'Cd'");
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(centrePixel(tinted)[ch], plain[ch] * c[ch], 1e-6 * plain[ch]) << ch;

    VolumeScene glow = boxScene();
    glow.field.emplace(test::volumeOf(test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 0.5f)));
    glow.fieldRole = VolumeScene::FieldRole::Emission;
    const Vec3d unlit = centrePixel(render(glow, orthoDown()));
    colourOf(glow);
    const Vec3d coloured = centrePixel(render(glow, orthoDown()));
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(coloured[ch], unlit[ch] * c[ch], 1e-6 * unlit[ch]) << ch;
}

TEST(Effects, ColourGridLoadsFromTheFileAndMustBeVec3)
{
    test::initOpenVdb();
    auto density = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {7, 7, 7}), 1.0f);
    density->setName("density");
    auto colour = openvdb::Vec3DGrid::create(openvdb::Vec3d(0.25, 0.5, 1.0));
    colour->setName("Cd");
    colour->tree().fill(openvdb::CoordBBox({0, 0, 0}, {7, 7, 7}), openvdb::Vec3d(1.0, 0.5, 0.25), true);
    const std::string path = test::scratchFolder() + "/coloured.vdb";
    test::writeVdb(path, {density, colour});
    Scene scene;
    scene.volume.file = path;
    scene.volume.color = "Cd";
    const VolumeScene loaded = VolumeScene::load(scene);
    ASSERT_TRUE(loaded.color);
    EXPECT_EQ(loaded.color->tree().getValue(openvdb::Coord(3, 3, 3)), openvdb::Vec3s(1.0f, 0.5f, 0.25f));
    EXPECT_EQ(loaded.color->background(), openvdb::Vec3s(0.25f, 0.5f, 1.0f));
    scene.volume.color = "density";
    try {
        VolumeScene::load(scene);
        ADD_FAILURE() << "a float grid was taken as a colour";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("a colour grid must hold vec3 values"), std::string::npos) << e.what();
    }
}

TEST(Effects, ColourGridWithNothingToTintRunsNoTint)
{
    VolumeScene scene = boxScene();
    scene.color = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.5f));
    EXPECT_EQ(render(scene, orthoDown()).stats.effects, "absorption");
}

/// The box lit from above, whose D is linear in y.
VolumeScene
litBox()
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaS = Vec3d(0.1);
    scene.lights = {lightFromAbove(2.0)};
    return scene;
}

/// The lit box with exact shadows and in @a mode, whose centre pixel must be the exact one.
std::pair<RenderResult, RenderResult>
litBoxExactAnd(ShadowMode mode)
{
    const VolumeScene scene = litBox();
    RenderSettings s = orthoDown();
    RenderResult exact = render(scene, s);
    s.shadows = mode;
    RenderResult tabulated = render(scene, s);
    EXPECT_NEAR(centrePixel(tabulated)[0], centrePixel(exact)[0], 1e-5 * centrePixel(exact)[0]) << nameOf(mode);
    return {std::move(exact), std::move(tabulated)};
}

/// The shadow cache holds D at voxel centres and interpolates it; on the box D is linear in
/// y, so the centre pixel is the exact shadow's.
TEST(Effects, ShadowCacheMatchesExactShadowsWhereDIsLinear)
{
    const auto [exact, cached] = litBoxExactAnd(ShadowMode::Cache);
    const VolumeScene scene = litBox();
    RenderSettings s = orthoDown();
    s.shadows = ShadowMode::Cache;
    // The cache casts one shadow ray per voxel a sample reaches, once: 9x the pixels over
    // the same voxels take 9x the exact shadow samples, and about as many cached.
    s.width = s.height = 3 * kPixels;
    const std::uint64_t cachedBig = render(scene, s).stats.shadowSamples;
    EXPECT_GE(cachedBig, cached.stats.shadowSamples);
    EXPECT_LT(cachedBig, 3 * cached.stats.shadowSamples / 2);
    s.shadows = ShadowMode::Exact;
    EXPECT_GT(render(scene, s).stats.shadowSamples, 8 * exact.stats.shadowSamples);
}

/// The shadow map holds D on a lattice along the light and blends it; on the box D is linear
/// in y, so the centre pixel is the exact shadow's, and no shadow ray is marched at all. The
/// map's memory is the side data --stats reports.
TEST(Effects, ShadowMapMatchesExactShadowsWhereDIsLinearAndMarchesNothing)
{
    const auto [exact, mapped] = litBoxExactAnd(ShadowMode::Map);
    EXPECT_EQ(mapped.stats.shadowSamples, 0u);
    EXPECT_GT(exact.stats.shadowSamples, 0u);
    EXPECT_GT(mapped.stats.shadowMapBytes, 0u);
    EXPECT_EQ(exact.stats.shadowMapBytes, 0u);
}

TEST(Effects, ShadowMapRefusesANonZeroBackgroundDensity)
{
    VolumeScene scene = litBox();
    auto grid = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 1.0f);
    grid->tree().root().setBackground(0.01f, /*updateChildNodes=*/true);
    scene.density = test::volumeOf(grid);
    RenderSettings s = orthoDown();
    s.shadows = ShadowMode::Map;
    try {
        render(scene, s);
        ADD_FAILURE() << "a map was swept over a non-zero background";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--shadows map: grid"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("non-zero background"), std::string::npos) << e.what();
    }
}

TEST(Effects, AovLayersAddUpToTheImage)
{
    test::initOpenVdb();
    VolumeScene scene{test::volumeOf(test::fogSphere(12.0f, openvdb::Vec3f(0.0f)))};
    scene.medium.sigmaA = Vec3d(0.05);
    scene.medium.sigmaS = Vec3d(0.4);
    scene.medium.source = Vec3d(0.01, 0.02, 0.0);
    scene.ambient = Vec3d(0.1);
    Light a = lightFromAbove(3.0), b;
    b.direction = Vec3d(1.0, 0.0, 1.0);
    b.color = Vec3d(1.0, 0.5, 0.2);
    scene.lights = {a, b};
    RenderSettings s = test::smallSettings(40, 30);
    s.background = Vec3d(0.3);
    s.aovs = {"transmittance", "emission", "scatter", "depth", "samples"};
    const RenderResult r = render(scene, s);
    std::uint64_t samples = 0;
    int opaque = 0;
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const std::size_t p = std::size_t(j) * s.width + i;
            const float* px = r.image.pixel(i, j);
            const double T = layer(r, "transmittance.R")[p];
            EXPECT_NEAR(px[3], 1.0 - T, 1e-6);
            for (int c = 0; c < 3; ++c) {
                const char* ch[3] = {"R", "G", "B"};
                const double e = layer(r, std::string("emission.") + ch[c])[p];
                const double sc = layer(r, std::string("scatter.") + ch[c])[p];
                EXPECT_NEAR(px[c], e + sc + 0.3 * T, 1e-5);
                const double l0 = layer(r, std::string("scatter_light0.") + ch[c])[p];
                const double l1 = layer(r, std::string("scatter_light1.") + ch[c])[p];
                EXPECT_LE(l0 + l1, sc + 1e-6);  // the rest is ambient
            }
            samples += std::uint64_t(layer(r, "samples.Y")[p]);
            const double depth = layer(r, "depth.Z")[p];
            if (T <= 0.5) {
                ++opaque;
                EXPECT_TRUE(std::isfinite(depth));
                EXPECT_LE(depth, layer(r, "depth_mean.Z")[p] + 12.0);
            } else {
                EXPECT_TRUE(std::isinf(depth));
            }
        }
    }
    EXPECT_EQ(samples, r.stats.samples);
    EXPECT_GT(opaque, 0);
}

/// Homogeneous box seen down z: opacity reaches 1/2 at ln 2 / sigma past the entry face.
TEST(Effects, DepthLayerMarksHalfOpacity)
{
    VolumeScene scene = boxScene();
    scene.medium.sigmaA = Vec3d(0.2);
    RenderSettings s = orthoDown();
    s.aovs = {"depth"};
    const RenderResult r = render(scene, s);
    const std::size_t pixel = kCentrePixel * kPixels + kCentrePixel;
    const double entry = 40.0 - kBoxHigh;
    EXPECT_NEAR(layer(r, "depth.Z")[pixel], entry + std::log(2.0) / 0.2, 1e-4);
    // The opacity-weighted mean of an exponential over 16 units.
    const double k = 0.2, L = kBoxEdge;
    const double mean = 1.0 / k - L * std::exp(-k * L) / -std::expm1(-k * L);
    EXPECT_NEAR(layer(r, "depth_mean.Z")[pixel], entry + mean, 0.05);
}

TEST(Effects, LitSparseEqualsDenseForEveryShadowMode)
{
    test::initOpenVdb();
    for (const ShadowMode mode : {ShadowMode::Exact, ShadowMode::Cache, ShadowMode::Map}) {
        for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
            VolumeScene scene{test::volumeOf(test::sparseIslands(7))};
            scene.medium.sigmaA = Vec3d(0.05, 0.1, 0.2);
            scene.medium.sigmaS = Vec3d(0.5);
            scene.medium.anisotropy = 0.4;
            scene.ambient = Vec3d(0.05);
            Light sun = lightFromAbove(3.0), bulb;
            bulb.type = Light::Type::Point;
            bulb.position = Vec3d(60.0, 80.0, 60.0);
            bulb.intensity = 4000.0;
            scene.lights = {sun, bulb};
            RenderSettings s = test::smallSettings(48, 36);
            s.sampler = sampler;
            s.shadows = mode;
            const RenderResult sparse = render(scene, s);
            s.dense = true;
            const RenderResult dense = render(scene, s);
            double worst = 0.0;
            for (std::size_t k = 0; k < sparse.image.rgba.size(); ++k) {
                worst = std::max(worst, double(std::abs(sparse.image.rgba[k] - dense.image.rgba[k])));
            }
            EXPECT_LE(worst, 1e-6) << nameOf(mode) << " "
                                   << (sampler == SamplerKind::Nearest ? "nearest" : "trilinear");
            EXPECT_GT(sparse.stats.shadowSamples, 0u);
        }
    }
}

TEST(Effects, LitRendersAreIdenticalForAnyThreadCount)
{
    test::initOpenVdb();
    VolumeScene scene{test::volumeOf(test::fogSphere(10.0f, openvdb::Vec3f(0.0f)))};
    scene.medium.sigmaS = Vec3d(0.6);
    scene.lights = {lightFromAbove(2.0)};
    RenderSettings s = test::smallSettings(40, 30);
    s.aovs = {"scatter", "depth"};
    s.threads = 1;
    const RenderResult one = render(scene, s);
    s.threads = 3;
    const RenderResult three = render(scene, s);
    EXPECT_EQ(one.image.rgba, three.image.rgba);
    ASSERT_EQ(one.image.layers.size(), three.image.layers.size());
    for (std::size_t l = 0; l < one.image.layers.size(); ++l) {
        EXPECT_EQ(one.image.layers[l].second, three.image.layers[l].second) << one.image.layers[l].first;
    }
    EXPECT_EQ(one.stats.shadowSamples, three.stats.shadowSamples);
}

} // namespace effects_test
} // namespace zeta
