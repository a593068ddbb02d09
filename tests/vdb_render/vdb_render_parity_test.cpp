/// zeta's vdb_render model against the vdb_render binary (OpenVDB 10, libopenvdb-tools) on the
/// same scenes, vdb_render's quirks pinned on small synthetic volumes, and the option glue.

#include "cli/vdb_render_options.h"
#include "support/input_error.h"
#include "support/test_volumes.h"
#include "vdb_render/vdb_render_model.h"
#include "zeta/error.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <openvdb/io/File.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace zeta {
namespace vdb_render_parity_test {

using openvdb::Vec3d;

constexpr const char* kVdbRender = "/usr/bin/vdb_render";
constexpr int kWidth = 320, kHeight = 240;
/// Without the cutoff no ray stops early and every sample shoots a full shadow ray, 20 to 50
/// times the work of the defaults: those scenes are rendered at half the size.
constexpr int kNoCutoffWidth = kWidth / 2, kNoCutoffHeight = kHeight / 2;
/// Both renderers get two threads, so their timings compare.
constexpr int kThreads = 2;
/// Parity: RMSE over every R, G, B and A value of the image.
constexpr double kMaxRmse = 1e-3;
/// A parity scene must show the volume: this much mean alpha at least.
constexpr double kMinMeanAlpha = 0.02;
/// Float rounding of values near 1 (pixels are float).
constexpr double kFloatTolerance = 1e-6;

/// vdb_render's optical depth per voxel of density 1 at the default coefficients (0.1 + 1.5).
constexpr double kDefaultExtinction = 1.6;

std::string
number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string
triple(const Vec3d& v)
{
    return number(v[0]) + "," + number(v[1]) + "," + number(v[2]);
}

std::string
quoted(const std::string& path)
{
    return "'" + path + "'";
}

/// vdb_render's command line for @a s, every option spelled out.
std::string
vdbRenderOptions(const VdbRenderSettings& s)
{
    std::string o = " -res " + std::to_string(s.width) + "x" + std::to_string(s.height) + " -cpus " +
                    std::to_string(s.threads) + " -absorb " + triple(s.absorb) + " -scatter " + triple(s.scatter) +
                    " -light " + triple(s.lightDir) + "," + triple(s.lightColor) + " -gain " + number(s.gain) +
                    " -cutoff " + number(s.cutoff) + " -step " + number(s.step) + " -shadowstep " +
                    number(s.shadowStep) + " -camera " +
                    (s.camera == VdbRenderCamera::Perspective ? "persp" : "ortho") + " -translate " +
                    triple(s.translate) + " -up " + triple(s.up) + " -aperture " + number(s.aperture) + " -frame " +
                    number(s.frame) + " -near " + number(s.nearPlane) + " -far " + number(s.farPlane);
    if (s.rotate) o += " -rotate " + triple(*s.rotate);
    if (s.lookat) o += " -lookat " + triple(*s.lookat);
    o += s.fov ? " -fov " + number(*s.fov) : " -focal " + number(s.focal);
    return o;
}

void
requireVdbRender()
{
    ASSERT_TRUE(std::filesystem::exists(kVdbRender))
        << kVdbRender << " not found: libopenvdb-tools is needed (tools/setup.sh installs it)";
}

/// The ray-tracing time vdb_render -v prints ("...completed in 0.316 sec" after "ray-tracing").
double
rayTraceSeconds(const std::string& log)
{
    std::ifstream in(log);
    std::string line;
    bool tracing = false;
    while (std::getline(in, line)) {
        if (line.find("ray-tracing") != std::string::npos) tracing = true;
        const std::size_t at = line.find("completed in ");
        if (tracing && at != std::string::npos) return std::atof(line.c_str() + at + 13);
    }
    return -1.0;
}

openvdb::FloatGrid::Ptr
readFloatGrid(const std::string& path)
{
    test::initOpenVdb();
    openvdb::io::File file(path);
    file.open();
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(file.beginName().gridName()));
    file.close();
    return grid;
}

/// Renders @a vdbPath with vdb_render (its files in @a dir) and with the model, and expects
/// them to agree.
void
expectParity(const std::string& dir, const std::string& vdbPath, VdbRenderSettings s, const std::string& what)
{
    ASSERT_NO_FATAL_FAILURE(requireVdbRender());
    s.threads = kThreads;
    const std::string exr = dir + "/vdb_render.exr", log = dir + "/vdb_render.log";
    const std::string command = std::string(kVdbRender) + " " + quoted(vdbPath) + " " + quoted(exr) +
                                vdbRenderOptions(s) + " -v > " + quoted(log) + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << what << ": " << command << "\nsee " << log;
    const Image theirs = readExr(exr);

    // The grid as vdb_render reads it (smoke1 is stored as half floats).
    const auto grid = readFloatGrid(vdbPath);
    RenderStats stats;
    const Image mine = renderVdbRenderModel(*grid, s, &stats);

    const ImageDifference d = compareImages(mine, theirs);
    const double zetaSeconds = stats.setupSeconds + stats.seconds;
    std::cout << "[ parity   ] " << what << " " << s.width << "x" << s.height << ": rmse " << d.rms << ", max |diff| "
              << d.maxAbs << " (" << d.describe() << "); zeta " << zetaSeconds << " s, vdb_render "
              << rayTraceSeconds(log) << " s, " << kThreads << " threads" << std::endl;
    ::testing::Test::RecordProperty(what + " rmse", number(d.rms));
    ::testing::Test::RecordProperty(what + " max_abs_diff", number(d.maxAbs));
    ASSERT_TRUE(d.sameSize) << what;
    EXPECT_LE(d.rms, kMaxRmse) << what << ": " << d.describe();
    // Every value as vdb_render's, to float rounding (measured: identical).
    EXPECT_LE(d.maxAbs, kFloatTolerance) << what << ": " << d.describe();
    // Not vacuous: the volume shows.
    EXPECT_GT(channelMean(theirs, 3), kMinMeanAlpha) << what << ": vdb_render's image is nearly empty";
}

std::string
smokePath()
{
    return std::string(ZETA_SHARED_ASSETS) + "/smoke1.vdb";
}

VdbRenderSettings
smallImage()
{
    VdbRenderSettings s;
    s.width = kWidth;
    s.height = kHeight;
    return s;
}

/// Everything vdb_render lets one change in the medium, away from its defaults, cutoff 0
/// included (on a smaller image, see kNoCutoffWidth).
void
setNonDefaultMedium(VdbRenderSettings& s)
{
    s.width = kNoCutoffWidth;
    s.height = kNoCutoffHeight;
    s.absorb = Vec3d(0.3, 0.1, 0.05);
    s.scatter = Vec3d(0.8, 1.5, 2.5);
    s.lightDir = Vec3d(-0.4, 0.9, 0.5);
    s.lightColor = Vec3d(1.0, 0.8, 0.5);
    s.gain = 0.5;
    s.step = 0.5;
    s.shadowStep = 1.0;
    s.cutoff = 0.0;
}

// smoke1's active voxels span world x [-33.5, 18.8], y [-12.1, 93], z [-25.9, 26.9].
const Vec3d kSmokeCentre(-7.4, 40.5, 0.5);

TEST(VdbRenderParity, Smoke1Defaults)
{
    VdbRenderSettings s = smallImage();
    s.translate = Vec3d(0.0, 40.0, 200.0);  // aims at the active voxels' centre by itself
    expectParity(test::scratchFolder(), smokePath(), s, "smoke1 defaults");
}

TEST(VdbRenderParity, Smoke1DefaultsAt640x480)
{
    VdbRenderSettings s;
    s.width = 2 * kWidth;
    s.height = 2 * kHeight;
    s.translate = Vec3d(0.0, 40.0, 200.0);
    expectParity(test::scratchFolder(), smokePath(), s, "smoke1 defaults");
}

TEST(VdbRenderParity, Smoke1NonDefaultMedium)
{
    VdbRenderSettings s = smallImage();
    setNonDefaultMedium(s);
    s.translate = Vec3d(60.0, 80.0, 150.0);
    s.lookat = kSmokeCentre;
    s.fov = 35.0;
    expectParity(test::scratchFolder(), smokePath(), s, "smoke1 medium");
}

TEST(VdbRenderParity, Smoke1OrthographicRotated)
{
    VdbRenderSettings s = smallImage();
    s.camera = VdbRenderCamera::Orthographic;
    s.translate = kSmokeCentre + Vec3d(0.0, 0.0, 100.0);
    s.rotate = Vec3d(-10.0, 15.0, 5.0);
    s.frame = 160.0;
    expectParity(test::scratchFolder(), smokePath(), s, "smoke1 ortho");
}

/// A fog sphere of radius 30 voxels (voxel 0.5, off-centre), written into @a dir for vdb_render.
std::string
writeSphere(const std::string& dir)
{
    const std::string path = dir + "/sphere.vdb";
    test::writeVdb(path, {test::fogSphere(15.0f, openvdb::Vec3f(3.0f, -2.0f, 1.0f), 0.5f)});
    return path;
}

const Vec3d kSphereCentre(3.0, -2.0, 1.0);

TEST(VdbRenderParity, SphereDefaults)
{
    const std::string dir = test::scratchFolder();
    VdbRenderSettings s = smallImage();
    s.translate = kSphereCentre + Vec3d(20.0, 25.0, 60.0);
    s.lookat = kSphereCentre;
    expectParity(dir, writeSphere(dir), s, "sphere defaults");
}

TEST(VdbRenderParity, SphereNonDefaultMedium)
{
    const std::string dir = test::scratchFolder();
    VdbRenderSettings s = smallImage();
    setNonDefaultMedium(s);
    s.translate = kSphereCentre + Vec3d(-30.0, 10.0, 55.0);
    s.lookat = kSphereCentre;
    s.focal = 35.0;
    s.up = Vec3d(0.2, 1.0, 0.0);
    expectParity(dir, writeSphere(dir), s, "sphere medium");
}

TEST(VdbRenderParity, SphereOrthographic)
{
    const std::string dir = test::scratchFolder();
    VdbRenderSettings s = smallImage();
    s.camera = VdbRenderCamera::Orthographic;
    s.translate = kSphereCentre + Vec3d(40.0, 30.0, 50.0);
    s.lookat = kSphereCentre;
    s.frame = 40.0;
    expectParity(dir, writeSphere(dir), s, "sphere ortho");
}

TEST(VdbRenderParity, SphereFromInside)
{
    // The eye inside the volume: rays start at the near plane, not at the bbox.
    const std::string dir = test::scratchFolder();
    VdbRenderSettings s = smallImage();
    s.translate = kSphereCentre + Vec3d(4.0, 3.0, 2.0);
    expectParity(dir, writeSphere(dir), s, "sphere inside");
}

TEST(VdbRenderParity, BlocksTooFarApartForTheLeafBitmap)
{
    // A second sphere 5200 voxels away on every axis makes the bbox 650^3 blocks, past
    // LeafOccupancy::kMaxBlocks: spans and shadow samples then come from the intersector.
    const std::string dir = test::scratchFolder();
    auto grid = test::fogSphere(15.0f, openvdb::Vec3f(3.0f, -2.0f, 1.0f), 0.5f);
    auto far = test::fogSphere(2.0f, openvdb::Vec3f(2600.0f), 0.5f);
    grid->tree().merge(far->tree());
    ASSERT_GT(openvdb::Coord(grid->evalActiveVoxelDim()).x() / 8, 640);
    const std::string path = dir + "/far_apart.vdb";
    test::writeVdb(path, {grid});
    VdbRenderSettings s = smallImage();
    s.translate = kSphereCentre + Vec3d(20.0, 25.0, 60.0);
    s.lookat = kSphereCentre;
    expectParity(dir, path, s, "far apart");
}

// ---- vdb_render's quirks, pinned on small volumes with known answers ----

/// A small orthographic view down −z of the middle of the box [0, 63]^3 from z = 100.
VdbRenderSettings
downZ()
{
    VdbRenderSettings s;
    s.width = 8;
    s.height = 8;
    s.threads = kThreads;
    s.camera = VdbRenderCamera::Orthographic;
    s.translate = Vec3d(32.0, 32.0, 100.0);
    s.rotate = Vec3d(0.0);  // given, so no aim at the bbox centre: straight down −z
    s.frame = 16.0;
    return s;
}

TEST(VdbRenderQuirks, FogThinnerThanCutoffRendersTransparent)
{
    // vdb_render drops every sample with density < cutoff (0.005).
    const auto grid = test::tileBox(openvdb::CoordBBox({0, 0, 0}, {63, 63, 63}), 0.004f);
    VdbRenderSettings s = downZ();
    const Image image = renderVdbRenderModel(*grid, s);
    for (float v : image.rgba) ASSERT_EQ(v, 0.0f);
    s.cutoff = 0.0;
    EXPECT_GT(channelMean(renderVdbRenderModel(*grid, s), 3), 0.1);
}

TEST(VdbRenderQuirks, OpaqueMediumStopsWithAlphaBelowOne)
{
    // Density 1: each step keeps T = e^-1.6 per channel; |T|^2 = 3 e^-6.4 < 0.005 after two
    // samples, so the ray stops there and alpha = 1 - e^-3.2 ~ 0.959 in a 64-voxel-deep box.
    // The first lattice point, on the bbox face z = 64, samples 0 and is dropped.
    const auto grid = test::tileBox(openvdb::CoordBBox({0, 0, 0}, {63, 63, 63}), 1.0f);
    RenderStats stats;
    const Image image = renderVdbRenderModel(*grid, downZ(), &stats);
    for (int k = 0; k < image.width * image.height; ++k) {
        EXPECT_NEAR(image.rgba[4 * k + 3], 1.0 - std::exp(-2.0 * kDefaultExtinction), kFloatTolerance) << k;
    }
    EXPECT_EQ(stats.terminated, stats.rays);
    EXPECT_EQ(stats.samples, 3 * stats.rays);
}

/// A slab two voxels thick in x (voxels 0 and 1), seen along +x: vdb_render's sample on the
/// bbox face x = 0 is dropped when the light lies toward −x, as its shadow ray starts on the
/// face it leaves through and misses the bbox.
struct Slab {
    openvdb::FloatGrid::Ptr grid = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {1, 15, 15}), 1.0f);
    VdbRenderSettings settings(const Vec3d& lightDir) const
    {
        VdbRenderSettings s;
        s.width = 8;
        s.height = 8;
        s.threads = kThreads;
        s.camera = VdbRenderCamera::Orthographic;
        s.translate = Vec3d(-50.0, 8.0, 8.0);
        s.lookat = Vec3d(0.0, 8.0, 8.0);
        s.frame = 4.0;
        s.lightDir = lightDir;
        return s;
    }
};

TEST(VdbRenderQuirks, SampleWhoseShadowRayMissesIsDropped)
{
    const Slab slab;
    const Image away = renderVdbRenderModel(*slab.grid, slab.settings(Vec3d(-1.0, 0.0, 0.0)));
    const Image toward = renderVdbRenderModel(*slab.grid, slab.settings(Vec3d(1.0, 0.0, 0.0)));
    const double albedo = 0.7 * 1.5 / kDefaultExtinction;
    const double oneStep = 1.0 - std::exp(-kDefaultExtinction);
    for (int k = 0; k < away.width * away.height; ++k) {
        // One sample left (x = 1), its shadow ray too short for a shadow sample.
        EXPECT_NEAR(away.rgba[4 * k + 0], albedo * oneStep, kFloatTolerance) << k;
        EXPECT_NEAR(away.rgba[4 * k + 3], oneStep, kFloatTolerance) << k;
        // Both samples (x = 0, 1) when the light lies the other way.
        EXPECT_NEAR(toward.rgba[4 * k + 3], 1.0 - std::exp(-2.0 * kDefaultExtinction), kFloatTolerance) << k;
    }
}

TEST(VdbRenderParity, SlabShadowMissLikeVdbRender)
{
    // The quirk above is vdb_render's own: it renders the slab the same way.
    const Slab slab;
    const std::string dir = test::scratchFolder();
    const std::string path = dir + "/slab.vdb";
    test::writeVdb(path, {slab.grid});
    VdbRenderSettings s = slab.settings(Vec3d(-1.0, 0.0, 0.0));
    s.width = kWidth;
    s.height = kHeight;
    expectParity(dir, path, s, "slab light -x");
}

TEST(VdbRenderQuirks, EmptyGridRendersTransparent)
{
    const auto grid = openvdb::FloatGrid::create(0.0f);
    RenderStats stats;
    const Image image = renderVdbRenderModel(*grid, downZ(), &stats);
    for (float v : image.rgba) ASSERT_EQ(v, 0.0f);
    EXPECT_EQ(stats.raysHit, 0u);
}

/// The smoke under @a s renders the same on one thread and on kThreads, and is not empty.
void
expectSameImageForAnyThreadCount(VdbRenderSettings s)
{
    const auto grid = readFloatGrid(smokePath());
    s.translate = Vec3d(0.0, 40.0, 200.0);
    s.threads = 1;
    const Image one = renderVdbRenderModel(*grid, s);
    s.threads = kThreads;
    const Image two = renderVdbRenderModel(*grid, s);
    EXPECT_EQ(compareImages(one, two).maxAbs, 0.0);
    EXPECT_GT(channelMean(one, 3), kMinMeanAlpha);
}

TEST(VdbRenderModel, SameImageForAnyThreadCount)
{
    VdbRenderSettings s;
    s.width = 64;
    s.height = 48;
    expectSameImageForAnyThreadCount(s);
}

TEST(VdbRenderModel, NodesWithoutOneActiveValueRenderTransparent)
{
    // A fuzzer's file (fuzz/findings/vdb_render/inverted-bbox-0d15a96d.vdb): internal nodes far
    // out and no active value left the intersector's bbox inverted, and its DDA overflowed int.
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().touchLeaf(openvdb::Coord(-(1 << 30), 5, 7));
    grid->tree().touchLeaf(openvdb::Coord(1 << 29, -3, 2));
    ASSERT_GT(grid->tree().leafCount(), 0u);
    ASSERT_EQ(grid->activeVoxelCount(), 0u);
    VdbRenderSettings s = smallImage();
    RenderStats stats;
    const Image image = renderVdbRenderModel(*grid, s, &stats);
    EXPECT_TRUE(std::all_of(image.rgba.begin(), image.rgba.end(), [](float v) { return v == 0.0f; }));
    EXPECT_EQ(stats.rays, std::uint64_t(s.width) * std::uint64_t(s.height));
}

/// The shadow cache's bound against exact shadows on smoke1 (RMSE of RGBA): the blend of
/// eight voxels' shadow depths, not a shadow ray per sample.
constexpr double kShadowCacheRmse = 5e-3;
/// The same for nodes two voxels apart.
constexpr double kCoarseShadowCacheRmse = 2e-2;

TEST(VdbRenderModel, ShadowCacheIsCloseToExactShadowsAndItsCoarserLatticeCastsFewerShadowRays)
{
    const auto grid = readFloatGrid(smokePath());
    VdbRenderSettings s = smallImage();
    s.translate = Vec3d(0.0, 40.0, 200.0);
    RenderStats exactStats, cacheStats;
    const Image exact = renderVdbRenderModel(*grid, s, &exactStats);
    s.shadowCache = true;
    const Image cached = renderVdbRenderModel(*grid, s, &cacheStats);
    const ImageDifference d = compareImages(exact, cached);
    std::cout << "[ cache    ] smoke1 " << s.width << "x" << s.height << ": " << d.describe() << "; shadow samples "
              << exactStats.shadowSamples << " exact, " << cacheStats.shadowSamples << " cache\n";
    EXPECT_LE(d.rms, kShadowCacheRmse) << d.describe();
    EXPECT_GT(d.maxAbs, 0.0) << "the cache interpolates: identical images would mean it was not used";
    // Primary work is the same: only the shadows differ. (At this size a node per voxel casts
    // about as many shadow samples as exact shadows: eight nodes per sample's cell.)
    EXPECT_EQ(cacheStats.samples, exactStats.samples);

    // A lattice twice as coarse: fewer shadow rays, more interpolation error.
    s.shadowCacheSpacing = 2;
    RenderStats coarseStats;
    const ImageDifference coarse = compareImages(exact, renderVdbRenderModel(*grid, s, &coarseStats));
    std::cout << "[ cache    ] spacing 2: " << coarse.describe() << "; shadow samples " << coarseStats.shadowSamples
              << "\n";
    EXPECT_LT(coarseStats.shadowSamples, cacheStats.shadowSamples / 2);
    EXPECT_LT(coarseStats.shadowSamples, exactStats.shadowSamples / 2);
    EXPECT_GT(coarse.rms, d.rms);
    EXPECT_LE(coarse.rms, kCoarseShadowCacheRmse) << coarse.describe();
}

TEST(VdbRenderModel, ShadowCacheGivesTheSameImageForAnyThreadCount)
{
    VdbRenderSettings s;
    s.width = 96;
    s.height = 72;
    s.shadowCache = true;
    expectSameImageForAnyThreadCount(s);
}

TEST(VdbRenderModel, RefusesAnAimItCannotTake)
{
    const auto grid = test::tileBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 1.0f);
    VdbRenderSettings s = downZ();
    s.rotate.reset();
    s.lookat = s.translate;  // vdb_render would silently keep looking down −z
    EXPECT_THROW(renderVdbRenderModel(*grid, s), InputError);
}

// ---- the option glue ----

VdbRenderSettings
parse(const cli::VdbRenderArgs& a, const std::string& step = "", const std::string& lookat = "",
      const std::string& fov = "")
{
    return cli::vdbRenderSettings(a, step, lookat, /*up=*/"", fov, /*res=*/"", /*threads=*/"");
}


TEST(VdbRenderOptions, DefaultsAreVdbRenders)
{
    const VdbRenderSettings s = parse(cli::VdbRenderArgs{});
    const VdbRenderSettings d;
    EXPECT_EQ(s.width, 1920);
    EXPECT_EQ(s.height, 1080);
    EXPECT_EQ(s.step, 1.0);
    EXPECT_EQ(s.shadowStep, 3.0);
    EXPECT_EQ(s.absorb, d.absorb);
    EXPECT_EQ(s.lightDir, Vec3d(0.3, 0.3, 0.0));
    EXPECT_EQ(s.lightColor, Vec3d(0.7));
    EXPECT_FALSE(s.lookat || s.rotate || s.fov);
    EXPECT_EQ(s.camera, VdbRenderCamera::Perspective);
}

TEST(VdbRenderOptions, LightWithThreeNumbersKeepsColour07)
{
    cli::VdbRenderArgs a;
    a.light = "1,2,3";
    VdbRenderSettings s = parse(a);
    EXPECT_EQ(s.lightDir, Vec3d(1.0, 2.0, 3.0));
    EXPECT_EQ(s.lightColor, Vec3d(0.7));
    a.light = "1,2,3,0.5,0.25,2";
    s = parse(a);
    EXPECT_EQ(s.lightColor, Vec3d(0.5, 0.25, 2.0));
    a.light = "1,2,3,4";
    EXPECT_NE(test::inputErrorOf([&] { parse(a); }).find("--light"), std::string::npos);
}

TEST(VdbRenderOptions, SharedOptionsTakeVdbRendersMeaning)
{
    cli::VdbRenderArgs a;
    a.camera = "ortho";
    a.absorb = "0.25";  // one number for all channels, as vdb_render
    const VdbRenderSettings s = cli::vdbRenderSettings(a, "0.5", "1,2,3", "0,0,1", "30", "320x240", "2");
    EXPECT_EQ(s.step, 0.5);
    EXPECT_EQ(*s.lookat, Vec3d(1.0, 2.0, 3.0));
    EXPECT_EQ(s.up, Vec3d(0.0, 0.0, 1.0));
    EXPECT_EQ(*s.fov, 30.0);
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 240);
    EXPECT_EQ(s.threads, 2);
    EXPECT_EQ(s.absorb, Vec3d(0.25));
    EXPECT_EQ(s.camera, VdbRenderCamera::Orthographic);
}

TEST(VdbRenderOptions, ExclusiveOptionsAreRefused)
{
    cli::VdbRenderArgs a;
    a.focal = "35";
    EXPECT_NE(test::inputErrorOf([&] { parse(a, "", "", "40"); }).find("--fov and --focal"), std::string::npos);
    a = cli::VdbRenderArgs{};
    a.rotate = "0,10,0";
    EXPECT_NE(test::inputErrorOf([&] { parse(a, "", "0,0,0"); }).find("--lookat and --rotate"), std::string::npos);
}

TEST(VdbRenderOptions, BadValuesNameTheirOption)
{
    const auto expectNamed = [](const cli::VdbRenderArgs& a, const std::string& step, const std::string& option) {
        const std::string message = test::inputErrorOf([&] { parse(a, step); });
        EXPECT_NE(message.find(option), std::string::npos) << "'" << message << "' should name " << option;
    };
    cli::VdbRenderArgs a;
    a.absorb = "-1,0,0";
    expectNamed(a, "", "--absorb");
    a = cli::VdbRenderArgs{};
    a.absorb = "0";
    a.scatter = "0,1,1";  // σa + σs = 0 in red: vdb_render's albedo is NaN there
    expectNamed(a, "", "--absorb");
    expectNamed(cli::VdbRenderArgs{}, "0", "--step");
    a = cli::VdbRenderArgs{};
    a.shadowstep = "abc";
    expectNamed(a, "", "--shadowstep");
    a = cli::VdbRenderArgs{};
    a.camera = "fisheye";
    expectNamed(a, "", "--camera");
    a = cli::VdbRenderArgs{};
    a.light = "0,0,0";
    expectNamed(a, "", "--light");
    a = cli::VdbRenderArgs{};
    a.near = "10";
    a.far = "5";
    expectNamed(a, "", "--far");
}

} // namespace vdb_render_parity_test
} // namespace zeta
