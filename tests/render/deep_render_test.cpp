/// @file deep_render_test.cpp
/// @brief Deep images as the renderer makes them: flattened by OpenEXR's rules they are the
/// flat render on every pixel (its emission and scatter layers too), their samples sorted and
/// non-overlapping, empty pixels without any; a holdout at a depth is the render clipped
/// there within a bound that falls as the samples grow; crops hold the whole render's pixels.

#include "render/renderer.h"
#include "support/test_volumes.h"
#include "zeta/error.h"
#include "zeta/limits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace zeta {
namespace deep_render_test {

using openvdb::Vec3d;

/// What "equal to the flat render" allows: float rounding of a pixel and of its samples.
constexpr double kFlattenTolerance = 1e-5;

/// A scene of the renderer's families, on in-memory grids.
struct Case {
    const char* name;
    VolumeScene scene;
    std::vector<std::string> aovs;
};

Case
constantSource()
{
    test::initOpenVdb();
    Scene s = RenderJob::emissionAbsorptionScene();
    s.medium.densityScale = 0.5;
    return {"constant source", VolumeScene::fromGrids(s, VolumeGrids{test::sparseIslands(7)}), {}};
}

Case
litSphere()
{
    test::initOpenVdb();
    Scene s;
    s.medium.sigmaA = Vec3d(0.05);
    s.medium.sigmaS = Vec3d(0.4);
    s.ambient = Vec3d(0.1);
    Light above, side;
    above.direction = Vec3d(0.0, 1.0, 0.0);
    above.intensity = 3.0;
    side.type = Light::Type::Point;
    side.position = Vec3d(40.0, 0.0, 20.0);
    side.color = Vec3d(1.0, 0.5, 0.2);
    side.intensity = 2000.0;
    s.lights = {above, side};
    return {"single scattering", VolumeScene::fromGrids(s, VolumeGrids{test::fogSphere(12.0f, openvdb::Vec3f(0.0f))}),
            {"emission", "scatter"}};
}

Case
emittingIslands()
{
    test::initOpenVdb();
    Scene s;
    s.medium.sigmaA = Vec3d(2.0);
    s.medium.emissionScale = 3.0;
    s.medium.emissionColor = Vec3d(1.0, 0.6, 0.2);
    const openvdb::FloatGrid::Ptr density = test::sparseIslands(3);
    return {"emission", VolumeScene::fromGrids(s, VolumeGrids{density, density}), {"emission"}};
}

RenderSettings
deepSettings(int samples)
{
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.deep = true;
    s.deepSamples = samples;
    return s;
}

/// The flat image's channel @a c (R, G, B, A) at pixel (i, j).
double
flat(const Image& image, int i, int j, int c)
{
    return image.pixel(i, j)[c];
}

const std::vector<float>&
layer(const Image& image, const std::string& name)
{
    for (const auto& [n, values] : image.layers) {
        if (n == name) return values;
    }
    throw std::runtime_error("no layer " + name);
}

TEST(DeepRender, FlattensToTheFlatRenderOnEveryPixelWithItsLayers)
{
    for (Case (*make)() : {constantSource, litSphere, emittingIslands}) {
        const Case k = make();
        for (const int n : {1, 4, 32}) {
            RenderSettings s = deepSettings(n);
            s.aovs = k.aovs;
            const RenderResult r = render(k.scene, s);
            ASSERT_TRUE(r.deep) << k.name;
            const DeepImage& deep = *r.deep;
            EXPECT_EQ(deep.window, r.image.window);
            int withSamples = 0;
            for (int j = 0; j < s.height; ++j) {
                for (int i = 0; i < s.width; ++i) {
                    const std::vector<DeepSample>& samples = deep.at(i, j);
                    withSamples += samples.empty() ? 0 : 1;
                    const std::array<double, 4> f = flattenDeep(samples);
                    for (int c = 0; c < 4; ++c) {
                        ASSERT_NEAR(f[c], flat(r.image, i, j, c), kFlattenTolerance)
                            << k.name << ", N " << n << ", pixel " << i << "," << j << ", channel " << c;
                    }
                    const std::vector<double> layers =
                        flattenDeepLayers(samples, deep.layersAt(i, j), deep.layers.size());
                    for (std::size_t l = 0; l < deep.layers.size(); ++l) {
                        ASSERT_NEAR(layers[l], layer(r.image, deep.layers[l])[r.image.indexOf(i, j)], kFlattenTolerance)
                            << k.name << ", " << deep.layers[l] << ", pixel " << i << "," << j;
                    }
                }
            }
            EXPECT_GT(withSamples, 10) << k.name;
        }
    }
}

TEST(DeepRender, NamesTheLayersThatSplitTheColourPerLightToo)
{
    const Case k = litSphere();
    RenderSettings s = deepSettings(8);
    s.aovs = {"transmittance", "emission", "scatter", "depth", "samples"};
    const RenderResult r = render(k.scene, s);
    const std::vector<std::string> want = {"emission.R",       "emission.G",       "emission.B",       "scatter.R",
                                           "scatter.G",        "scatter.B",        "scatter_light0.R", "scatter_light0.G",
                                           "scatter_light0.B", "scatter_light1.R", "scatter_light1.G", "scatter_light1.B"};
    EXPECT_EQ(r.deep->layers, want);
    for (std::size_t p = 0; p < r.deep->pixels.size(); ++p) {
        ASSERT_EQ(r.deep->layerValues[p].size(), r.deep->pixels[p].size() * want.size());
    }
}

TEST(DeepRender, SamplesAreSortedNonOverlappingWithinTheirBudgetAndEmptyPixelsHaveNone)
{
    const Case k = constantSource();
    for (const int n : {1, 3, 32}) {
        const RenderResult r = render(k.scene, deepSettings(n));
        int empty = 0;
        for (int j = 0; j < r.image.height; ++j) {
            for (int i = 0; i < r.image.width; ++i) {
                const std::vector<DeepSample>& samples = r.deep->at(i, j);
                EXPECT_LE(int(samples.size()), n);
                if (flat(r.image, i, j, 3) == 0.0 && flat(r.image, i, j, 0) == 0.0) {
                    EXPECT_TRUE(samples.empty()) << "pixel " << i << "," << j;
                    ++empty;
                }
                for (std::size_t q = 0; q < samples.size(); ++q) {
                    EXPECT_LT(samples[q].Z, samples[q].ZBack);
                    if (q > 0) EXPECT_LE(samples[q - 1].ZBack, samples[q].Z);
                }
            }
        }
        EXPECT_GT(empty, 0) << "the islands leave some pixels empty";
    }
}

/// Max over pixels and channels of |holdout of the deep image at z - the render clipped at z|,
/// at depths across the volume's.
double
holdoutError(const Case& k, int n, double step = 0.5)
{
    RenderSettings s = deepSettings(n);
    s.stepVoxels = step;
    const RenderResult r = render(k.scene, s);
    double zMin = std::numeric_limits<double>::infinity(), zMax = 0.0;
    for (const auto& samples : r.deep->pixels) {
        if (samples.empty()) continue;
        zMin = std::min(zMin, double(samples.front().Z));
        zMax = std::max(zMax, double(samples.back().ZBack));
    }
    double worst = 0.0;
    for (const double f : {0.3, 0.5, 0.7}) {
        const double z = zMin + f * (zMax - zMin);
        RenderSettings clipped = s;
        clipped.deep = false;
        clipped.camera.clipFar = z;
        const RenderResult c = render(k.scene, clipped);
        for (int j = 0; j < s.height; ++j) {
            for (int i = 0; i < s.width; ++i) {
                const std::array<double, 4> h = flattenDeep(holdOutBehind(r.deep->at(i, j), z));
                for (int ch = 0; ch < 4; ++ch) worst = std::max(worst, std::abs(h[ch] - flat(c.image, i, j, ch)));
            }
        }
    }
    return worst;
}

TEST(DeepRender, AHoldoutAtADepthIsTheRenderClippedThereWithinABoundThatFallsWithTheSamples)
{
    for (Case (*make)() : {constantSource, litSphere}) {
        const Case k = make();
        // One sample a step: what is left is the step's own discretization (the clip samples
        // the cut step at its own offset, the holdout cuts the whole step's), which falls with the step.
        const double floor = holdoutError(k, kMaxDeepSamples);
        EXPECT_LT(holdoutError(k, kMaxDeepSamples, 0.125), floor / 4.0) << k.name;
        // A sample holds at most 1/N of the pixel's opacity and its first step's: the holdout errs by less.
        double last = 1.0;
        for (const int n : {4, 16, 64}) {
            const double e = holdoutError(k, n);
            EXPECT_LT(e, 1.0 / n + floor) << k.name << ", N " << n;
            EXPECT_LT(e, last) << k.name << ", N " << n;
            last = e;
        }
    }
}

TEST(DeepRender, ACropHoldsTheWholeRendersDeepPixels)
{
    const Case k = litSphere();
    RenderSettings s = deepSettings(8);
    s.aovs = k.aovs;
    const RenderResult whole = render(k.scene, s);
    s.crop = PixelRect{7, 5, 31, 22};
    const RenderResult part = render(k.scene, s);
    EXPECT_EQ(part.deep->window, *s.crop);
    EXPECT_EQ(part.deep->displayWidth, s.width);
    for (int j = s.crop->y0; j < s.crop->y1; ++j) {
        for (int i = s.crop->x0; i < s.crop->x1; ++i) {
            ASSERT_EQ(part.deep->at(i, j), whole.deep->at(i, j)) << i << "," << j;
            ASSERT_EQ(part.deep->layersAt(i, j), whole.deep->layersAt(i, j)) << i << "," << j;
        }
    }
}

TEST(DeepRender, ClipPlanesOutsideTheVolumeLeaveTheImageBitIdentical)
{
    const Case k = constantSource();
    RenderSettings s = deepSettings(8);
    s.deep = false;
    const RenderResult open = render(k.scene, s);
    s.camera.clipNear = 1e-3;
    s.camera.clipFar = 1e6;
    EXPECT_EQ(render(k.scene, s).image.rgba, open.image.rgba);
    s.camera.clipNear = 1e5;
    const RenderResult beyond = render(k.scene, s);
    EXPECT_TRUE(std::all_of(beyond.image.rgba.begin(), beyond.image.rgba.end(), [](float v) { return v == 0.0f; }));
}

TEST(DeepRender, RefusesRgbExtinctionAndTheStudyRules)
{
    Case k = constantSource();
    k.scene.medium.sigmaA = Vec3d(0.5, 1.0, 2.0);
    try {
        render(k.scene, deepSettings(8));
        ADD_FAILURE() << "RGB extinction accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--deep: the extinction differs between R, G and B"), std::string::npos)
            << e.what();
    }
    RenderSettings s = deepSettings(8);
    s.quadrature = Quadrature::Linear;
    EXPECT_THROW(render(constantSource().scene, s), InputError);
    s = deepSettings(0);
    EXPECT_THROW(render(constantSource().scene, s), InputError);
    s = deepSettings(8);
    s.camera.clipNear = 2.0;
    s.camera.clipFar = 1.0;
    EXPECT_THROW(render(constantSource().scene, s), InputError);
}

} // namespace deep_render_test
} // namespace zeta
