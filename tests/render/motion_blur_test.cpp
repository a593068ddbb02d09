/// @file motion_blur_test.cpp
/// @brief Eulerian motion blur: a box moving at constant velocity covers a ray for its share
/// of the shutter (the pixel is that share of the static opacity within the error of N
/// stratified times, never the opacity of the time-averaged density); a static medium (zero
/// velocity or zero shutter) renders the static image bit for bit; sparse equals dense with
/// lights and moving shadows; bad velocity grids and combinations are refused by name.

#include "render/renderer.h"
#include "support/input_error.h"
#include "support/test_volumes.h"
#include "zeta/error.h"
#include "zeta/image_difference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace zeta {
namespace motion_blur_test {

using openvdb::Vec3d;

/// A 16^3 box of density 1 at [0, 15]^3 (nearest: it fills [-1/2, 15 1/2]^3), moving at
/// kSpeed along x; the shutter of one frame at 1 fps moves it by kSpeed in all.
constexpr double kSpeed = 16.0, kSigma = 0.1, kEdge = 16.0;
constexpr int kWidth = 48, kRays = 16;

VolumeScene
movingBox(const Vec3d& velocity)
{
    test::initOpenVdb();
    Scene s;
    s.medium.sigmaA = Vec3d(kSigma);
    s.settings.motion.enabled = true;
    const openvdb::Vec3SGrid::Ptr v = openvdb::Vec3SGrid::create(openvdb::Vec3s(velocity));
    v->setName("vel");
    return VolumeScene::fromGrids(s, VolumeGrids{test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 1.0f),
                                                 nullptr, nullptr, nullptr, v});
}

/// An orthographic view down -z, pixel i's ray at x = i - 15.5, every row inside the box.
RenderSettings
lookingDown()
{
    RenderSettings s;
    s.width = kWidth;
    s.height = 4;
    s.sampler = SamplerKind::Nearest;
    s.zeta = ZetaMode::Exact;
    s.minTransmittance = 0.0;
    s.camera.orthoWidth = double(kWidth);
    s.camera.eye = Vec3d(8.0, 7.5, 40.0);
    s.camera.lookat = Vec3d(8.0, 7.5, 7.5);
    s.motion.enabled = true;
    s.motion.open = -0.5;
    s.motion.close = 0.5;
    s.motion.fps = 1.0;
    s.motion.samples = kRays;
    return s;
}

/// The share of the shutter [-1/2, 1/2] in which the box covers the ray at x.
double
coveredShare(double x)
{
    const double from = std::max(-0.5, (x - 15.5) / kSpeed), to = std::min(0.5, (x + 0.5) / kSpeed);
    return std::max(0.0, to - from);
}

TEST(MotionBlur, AMovingBoxCoversARayForItsShareOfTheShutterNotByItsMeanDensity)
{
    const VolumeScene scene = movingBox(Vec3d(kSpeed, 0.0, 0.0));
    const RenderResult r = render(scene, lookingDown());
    const double opacity = -std::expm1(-kSigma * kEdge);
    int partial = 0;
    for (int i = 0; i < kWidth; ++i) {
        const double x = i - 15.5, f = coveredShare(x);
        const double alpha = r.image.pixel(i, 1)[3];
        // One stratum at each end of the covered interval may be counted either way.
        EXPECT_NEAR(alpha, f * opacity, 2.0 * opacity / kRays + 1e-6) << "x " << x << ", covered " << f;
        if (f > 0.2 && f < 0.8) {
            ++partial;
            // The time-averaged density (f along the whole ray) would be more opaque.
            EXPECT_GT(-std::expm1(-kSigma * kEdge * f) - alpha, 0.05) << "x " << x;
        }
        if (f == 1.0) EXPECT_EQ(alpha, float(opacity)) << "x " << x << ": every time sees the whole box";
    }
    EXPECT_GT(partial, 5);
    EXPECT_EQ(r.stats.rays, std::uint64_t(kWidth * 4 * kRays));
}

TEST(MotionBlur, ZeroVelocityOrAZeroShutterRendersTheStaticImageBitForBit)
{
    RenderSettings still = lookingDown();
    still.motion.enabled = false;
    const RenderResult reference = render(movingBox(Vec3d(0.0)), still);
    EXPECT_EQ(render(movingBox(Vec3d(0.0)), lookingDown()).image.rgba, reference.image.rgba);
    RenderSettings closed = lookingDown();
    closed.motion.open = closed.motion.close = 0.0;
    EXPECT_EQ(render(movingBox(Vec3d(kSpeed, 0.0, 0.0)), closed).image.rgba, reference.image.rgba);
    // Not vacuous: the box shows, and moving it changes the image.
    EXPECT_GT(reference.image.pixel(23, 1)[3], 0.5f);
    EXPECT_NE(render(movingBox(Vec3d(kSpeed, 0.0, 0.0)), lookingDown()).image.rgba, reference.image.rgba);
}

/// A fog sphere turning about z (and drifting), lit from above with exact shadows.
VolumeScene
turningSphere()
{
    test::initOpenVdb();
    Scene s;
    s.medium.sigmaA = Vec3d(0.05);
    s.medium.sigmaS = Vec3d(0.3);
    Light above;
    above.direction = Vec3d(0.3, 1.0, 0.2);
    above.intensity = 2.0;
    s.lights = {above};
    s.ambient = Vec3d(0.05);
    s.settings.motion.enabled = true;
    const openvdb::Vec3SGrid::Ptr v = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    auto acc = v->getAccessor();
    for (int x = -16; x <= 16; ++x) {
        for (int y = -16; y <= 16; ++y) {
            for (int z = -16; z <= 16; ++z) acc.setValue(openvdb::Coord(x, y, z), openvdb::Vec3s(-0.8f * y + 3.0f, 0.8f * x, 0.0f));
        }
    }
    return VolumeScene::fromGrids(s, VolumeGrids{test::fogSphere(12.0f, openvdb::Vec3f(0.0f)), nullptr, nullptr,
                                                 nullptr, v});
}

TEST(MotionBlur, SparseAndDenseAgreeWithMovingShadows)
{
    const VolumeScene scene = turningSphere();
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.motion.enabled = true;
    s.motion.samples = 4;
    s.motion.fps = 1.0;
    s.aovs = {"transmittance", "scatter"};
    const RenderResult sparse = render(scene, s);
    s.dense = true;
    const RenderResult dense = render(scene, s);
    const ImageDifference d = compareImages(sparse.image, dense.image);
    EXPECT_LE(d.maxAbs, 1e-6) << d.describe();
    EXPECT_LE(sparse.stats.samples, dense.stats.samples);
    EXPECT_GT(sparse.stats.shadowSamples, 0u);
    // Moving at all: the still sphere's image differs.
    RenderSettings still = s;
    still.dense = false;
    still.motion.enabled = false;
    EXPECT_GT(compareImages(sparse.image, render(scene, still).image).maxAbs, 1e-3);
    // The transmittance layer is the mean of the rays' T: 1 - alpha for a grey medium.
    for (std::size_t p = 0; p < sparse.image.rgba.size() / 4; ++p) {
        ASSERT_NEAR(sparse.image.layers[0].second[p], 1.0 - sparse.image.rgba[4 * p + 3], 1e-6);
    }
}

TEST(MotionBlur, ACropAndAnyThreadCountHoldTheWholeRendersPixels)
{
    const VolumeScene scene = turningSphere();
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.motion.enabled = true;
    s.motion.samples = 3;
    s.motion.fps = 2.0;
    const RenderResult whole = render(scene, s);
    s.threads = 1;
    EXPECT_EQ(render(scene, s).image.rgba, whole.image.rgba);
    s.crop = PixelRect{5, 3, 27, 17};
    const RenderResult part = render(scene, s);
    for (int j = s.crop->y0; j < s.crop->y1; ++j) {
        for (int i = s.crop->x0; i < s.crop->x1; ++i) {
            for (int c = 0; c < 4; ++c) ASSERT_EQ(part.image.pixel(i, j)[c], whole.image.pixel(i, j)[c]) << i << "," << j;
        }
    }
}


TEST(MotionBlur, BadVelocityGridsAndCombinationsAreRefusedByName)
{
    test::initOpenVdb();
    Scene s;
    s.settings.motion.enabled = true;
    const auto box = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {7, 7, 7}), 1.0f);
    EXPECT_NE(test::inputErrorOf([&] { VolumeScene::fromGrids(s, VolumeGrids{box}); }).find("motion blur needs a velocity grid"),
              std::string::npos);
    const auto scalar = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {7, 7, 7}), 1.0f);
    scalar->setName("speed");
    EXPECT_NE(test::inputErrorOf([&] { VolumeScene::fromGrids(s, VolumeGrids{box, nullptr, nullptr, nullptr, scalar}); })
                  .find("speed: a velocity grid must hold vec3 values, this one holds float"),
              std::string::npos);
    auto scaled = openvdb::Vec3SGrid::create(openvdb::Vec3s(1.0f));
    scaled->setName("vel");
    scaled->setTransform(openvdb::math::Transform::createLinearTransform(2.0));
    EXPECT_NE(test::inputErrorOf([&] { VolumeScene::fromGrids(s, VolumeGrids{box, nullptr, nullptr, nullptr, scaled}); })
                  .find("vel: its transform differs from that of the density grid"),
              std::string::npos);
    auto infinite = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    infinite->setName("vel");
    infinite->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(0.0f, INFINITY, 0.0f));
    EXPECT_NE(test::inputErrorOf([&] { VolumeScene::fromGrids(s, VolumeGrids{box, nullptr, nullptr, nullptr, infinite}); })
                  .find("must be finite"),
              std::string::npos);

    const VolumeScene scene = movingBox(Vec3d(kSpeed, 0.0, 0.0));
    RenderSettings cached = lookingDown();
    cached.shadows = ShadowMode::Cache;
    EXPECT_NE(test::inputErrorOf([&] { render(scene, cached); }).find("--motion-blur with --shadows cache"), std::string::npos);
    RenderSettings deep = lookingDown();
    deep.deep = true;
    EXPECT_NE(test::inputErrorOf([&] { render(scene, deep); }).find("--motion-blur with --deep"), std::string::npos);
    RenderSettings depth = lookingDown();
    depth.aovs = {"depth"};
    EXPECT_NE(test::inputErrorOf([&] { render(scene, depth); }).find("--motion-blur with --aov depth"), std::string::npos);
    for (const auto& [open, close, fps, n] : {std::tuple{0.5, -0.5, 24.0, 16}, std::tuple{0.0, 0.5, 0.0, 16},
                                              std::tuple{0.0, 0.5, 24.0, 0}}) {
        RenderSettings bad = lookingDown();
        bad.motion.open = open;
        bad.motion.close = close;
        bad.motion.fps = fps;
        bad.motion.samples = n;
        EXPECT_THROW(render(scene, bad), InputError);
    }
}

} // namespace motion_blur_test
} // namespace zeta
