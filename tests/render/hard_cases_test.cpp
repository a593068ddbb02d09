/// Hard cases stay numerically stable: optical depths per step from 1e-12 to 1e6, a total
/// depth of a million, transmittance sinking through the denormals, rays a million voxels
/// long, a grid a million voxels from the origin, the camera inside, rays along axes and
/// grazing leaf and tile faces or touching one voxel corner, empty, single-voxel and
/// single-tile grids, a step longer than the grid, denormal voxels, half and double grids,
/// and spans ending exactly on a sample. Every case checks: no NaN or Inf, 0 <= T <= 1,
/// T never rising along the ray, and the closed form where there is one.

#include "core/ray_box.h"
#include "integrate/optical_table.h"
#include "integrate/ray_march.h"
#include "support/march_ray.h"
#include "support/render_helpers.h"
#include "support/test_volumes.h"
#include "support/tree_voxels.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "vdb/span_walker.h"
#include "zeta/image_difference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeta {
namespace hard_cases_test {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::Vec3d;

/// Odd, so the centre pixel's ray passes through the eye exactly (screen coordinate 0).
constexpr int kImageSide = 9;
constexpr int kCentre = kImageSide / 2;

/// Pixels are float: ~6e-8 relative per channel; 1e-6 covers that and the double sums.
constexpr double kFloatPixelTolerance = 1e-6;

/// T and alpha of one ray in double, against the closed form: a few ulps per step over up
/// to 2e6 steps (2e6 * 1.1e-16 = 2.2e-10 if every rounding leaned the same way).
constexpr double kLongRayTolerance = 1e-9;

/// Ray-level results in double against a closed form: a few roundings per step over at
/// most ~100 steps, and the table's interpolation (h^2/24 relative to phi, h = 3.7 x / 4096
/// for the boxes with a hot voxel) stay orders of magnitude below this.
constexpr double kRayTolerance = 1e-6;

/// The sparse and dense paths, or the same scene at two places: the project's promise.
constexpr double kImageTolerance = 1e-6;

/// The density of the homogeneous boxes, and the hot voxel beside them: kHotRatio times
/// denser, off the rays checked, so the table tabulates the box's per-step depth between
/// its nodes instead of answering it through the exact branch (at x = maxDepth).
constexpr float kDensity = 0.35f;
constexpr float kHotRatio = 3.7f;

/// A ray touching a box in one point crosses it for at most the rounding of its slab
/// times (~1e-16 voxels here): far below this depth, which a real chord (>= 1e-3) exceeds.
constexpr double kPointChordDepth = 1e-12;

/// Below this T must be exactly 0: the flush RayResult applies.
constexpr double kFlush = RayResult::kFlushTransmittance;

/// Timings: the fastest of this many renders, interleaved, is the least noisy estimate.
constexpr int kTimingRuns = 5;
/// How much slower a render whose T crosses the denormal range may be than one whose T
/// stays normal, at the same sample count.
constexpr double kMaxDenormalSlowdown = 3.0;
/// The same for a ray whose T would linger in the denormal range for nearly its whole
/// length: without the flush that render was 2.3x to 3.4x slower on the project's 2-core
/// AMD EPYC VM (both zeta modes, several runs), with it 0.95x to 1.15x; 1.5 catches the
/// regression and leaves room for timing noise on either side.
constexpr double kMaxLingeringSlowdown = 1.5;

using test::describe;
using test::forEachZetaAndPath;
using test::relativeError;

/// Calls f(settings) for both samplers, both zeta modes and both paths.
template <typename F>
void
forEachSamplerZetaAndPath(test::EaSettings s, F&& f)
{
    for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        s.sampler = sampler;
        forEachZetaAndPath(s, f);
    }
}

/// Emission (0, 1, 0) and background (1, 0, 0): red is T itself, so a float pixel keeps
/// T's relative precision however small it is (1 - alpha would not); green is C.
void
readTransmittance(test::EaSettings& s)
{
    s.emission = Vec3d(0.0, 1.0, 0.0);
    s.background = Vec3d(1.0, 0.0, 0.0);
}

struct Pixel {
    double T, C, alpha;
};

Pixel
pixelAt(const Image& image, int i, int j)
{
    const float* px = image.pixel(i, j);
    return {double(px[0]), double(px[1]), double(px[3])};
}

/// What every pixel must hold: finite channels, no negative colour (sources and
/// backgrounds here are >= 0), alpha = 1 - T in [0, 1]. Reports the first bad pixel.
void
expectSaneImage(const Image& image, const std::string& what)
{
    for (int j = 0; j < image.height; ++j) {
        for (int i = 0; i < image.width; ++i) {
            const float* px = image.pixel(i, j);
            bool ok = px[3] <= 1.0f;
            for (int c = 0; c < 4; ++c) ok = ok && std::isfinite(px[c]) && px[c] >= 0.0f;
            if (!ok) {
                ADD_FAILURE() << what << ": pixel (" << i << ", " << j << ") = " << px[0] << " " << px[1] << " "
                              << px[2] << " " << px[3];
                return;
            }
        }
    }
}

/// The lattice the renderer marches for pixel (i, j): the camera ray in index space,
/// clipped to the support box. Nothing if it misses.
std::optional<RayLattice>
pixelLattice(const DensityVolume& volume, const test::EaSettings& s, int i, int j)
{
    if (volume.valueVoxels().empty()) return std::nullopt;
    const Camera camera = Camera::resolve(s.camera, volume.worldBounds(), s.width, s.height);
    const WorldRay w = camera.ray(i, j);
    const auto& map = *volume.grid().transform().baseMap();
    const Vec3d o = map.applyInverseMap(w.origin), d = map.applyInverseJacobian(w.dir);
    double t0, t1;
    if (!clipToBox(o, d, supportBox(volume.valueVoxels(), s.sampler), t0, t1)) return std::nullopt;
    return RayLattice{o + d * t0, d, t1 - t0, s.stepVoxels * volume.minVoxelSize()};
}

/// @brief The renderer's sparse march of one index ray (Riemann rule, the settings' sampler,
/// zeta mode and table), in double: what the float image cannot show.
class SparseMarch {
public:
    SparseMarch(const DensityVolume& volume, const test::EaSettings& s)
        : mVolume(volume), mSampler(s.sampler), mZeta(s.zeta), mTopology(volume.grid(), s.sampler),
          mTable(s.extinction * s.stepVoxels * volume.minVoxelSize() * std::max(0.0, double(volume.maxValue())),
                 s.tableSize),
          mMedium{s.extinction, s.emission, double(volume.grid().background()), s.minTransmittance}
    {
    }

    RayResult operator()(const RayLattice& ray) const
    {
        if (mSampler == SamplerKind::Nearest) return withSampler<NearestSampler>(ray);
        return withSampler<TrilinearSampler>(ray);
    }

private:
    template <template <typename> class SamplerT>
    RayResult withSampler(const RayLattice& ray) const
    {
        SpanWalker walker(mTopology);
        walker.start(ray.entry, ray.dir, ray.length);
        SamplerT<TreeVoxels> density{TreeVoxels(mVolume.grid().tree())};
        if (mZeta == ZetaMode::Exact) return marchRay<RiemannRule>(ray, walker, density, ExactZeta{}, mMedium);
        return marchRay<RiemannRule>(ray, walker, density, TableZeta{&mTable}, mMedium);
    }

    const DensityVolume& mVolume;
    SamplerKind mSampler;
    ZetaMode mZeta;
    SpanTopology mTopology;
    OpticalTable mTable;
    EmissionAbsorption mMedium;
};

/// @brief Marches the prefixes of @a ray that end every @a every full steps, then the whole
/// ray, and checks what must hold after each: finite, 0 <= T <= 1, 0 <= alpha <= 1, T never
/// rising and alpha never falling. Returns the whole ray's result.
/// @details A prefix of k full steps (a dyadic step keeps k dt / dt = k exact) takes the
/// same samples in the same order as the whole ray's first k steps: it is the ray's state
/// after step k.
template <typename MarchF>
RayResult
expectMonotoneAlong(const RayLattice& ray, MarchF&& march, const std::string& what, std::int64_t every = 1)
{
    RayResult previous;  // before the first step: T = 1, alpha = 0
    auto check = [&](const RayResult& r, const std::string& where) {
        const bool finite = std::isfinite(r.T) && std::isfinite(r.alpha) && std::isfinite(r.C[0]) &&
                            std::isfinite(r.C[1]) && std::isfinite(r.C[2]);
        EXPECT_TRUE(finite) << what << " " << where;
        EXPECT_TRUE(r.T >= 0.0 && r.T <= 1.0) << what << " " << where << ": T " << r.T;
        EXPECT_TRUE(r.alpha >= 0.0 && r.alpha <= 1.0) << what << " " << where << ": alpha " << r.alpha;
        EXPECT_LE(r.T, previous.T) << what << " " << where << ": T rose";
        EXPECT_GE(r.alpha, previous.alpha) << what << " " << where << ": alpha fell";
        previous = r;
    };
    const std::int64_t K = ray.fullSteps();
    for (std::int64_t k = every; k <= K; k += every) {
        RayLattice prefix = ray;
        prefix.length = double(k) * ray.dt;
        EXPECT_EQ(prefix.fullSteps(), k) << what << ": the prefix must end on its step boundary";
        check(march(prefix), "after step " + std::to_string(k));
    }
    const RayResult whole = march(ray);
    check(whole, "whole ray");
    return whole;
}

/// Checks the centre pixel's ray of @a s along its steps; returns its result.
RayResult
expectMonotoneCentreRay(const DensityVolume& volume, const test::EaSettings& s, const std::string& what)
{
    const auto ray = pixelLattice(volume, s, kCentre, kCentre);
    EXPECT_TRUE(ray) << what << ": the centre ray must hit the volume";
    if (!ray) return RayResult{};
    return expectMonotoneAlong(*ray, SparseMarch(volume, s), what);
}

/// A box of kDensity plus the hot voxel at @a hot (off the rays checked).
openvdb::FloatGrid::Ptr
boxWithHotVoxel(const CoordBBox& box, const Coord& hot, float density = kDensity)
{
    auto grid = test::voxelBox(box, density);
    grid->tree().setValueOn(hot, kHotRatio * density);
    return grid;
}

/// An orthographic camera looking along -z at (x, y), kImageSide pixels over @a width.
test::EaSettings
lookDownZ(double x, double y, double zAbove, double width = 2.0)
{
    test::EaSettings s = test::smallSettings(kImageSide, kImageSide);
    s.camera.eye = Vec3d(x, y, zAbove);
    s.camera.lookat = Vec3d(x, y, zAbove - 1.0);
    s.camera.orthoWidth = width;
    return s;
}

/// @brief Nearest sampler, a constant density @a rho over the whole support box: every
/// sample reads rho, and the tail step is exact, so T = exp(-sigma rho l) for the chord l
/// of each pixel's ray, whatever the step. Returns how many rays hit.
int
expectBeerLambertPerPixel(const DensityVolume& volume, const test::EaSettings& s, double rho, const std::string& what)
{
    const RenderResult r = render(volume, s);
    expectSaneImage(r.image, what);
    int hits = 0;
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const auto ray = pixelLattice(volume, s, i, j);
            const double depth = ray ? s.extinction * rho * ray->length : 0.0;
            const Pixel p = pixelAt(r.image, i, j);
            const std::string where = what + " pixel (" + std::to_string(i) + ", " + std::to_string(j) + ")";
            EXPECT_LE(relativeError(p.T, std::exp(-depth)), kFloatPixelTolerance) << where;
            const double alpha = -std::expm1(-depth);
            EXPECT_LE(std::abs(p.alpha - alpha), kFloatPixelTolerance * alpha) << where;
            hits += ray ? 1 : 0;
        }
    }
    return hits;
}

/// Sparse and dense images of @a s agree to kImageTolerance, and both are sane.
void
expectSparseMatchesDense(const DensityVolume& volume, test::EaSettings s, const std::string& what)
{
    s.dense = false;
    const RenderResult sparse = render(volume, s);
    s.dense = true;
    const RenderResult dense = render(volume, s);
    expectSaneImage(sparse.image, what + " sparse");
    expectSaneImage(dense.image, what + " dense");
    const auto d = compareImages(sparse.image, dense.image);
    EXPECT_LE(d.maxAbs, kImageTolerance) << what << ": " << d.describe();
}

TEST(HardCases, PerStepOpticalDepthFromOneTrillionthToAMillion)
{
    // A box 8 voxels deep along z: 16 steps of half a voxel, every one of depth x.
    const CoordBBox box({-2, -2, 0}, {2, 2, 7});
    const DensityVolume volume = test::volumeOf(boxWithHotVoxel(box, Coord(2, 2, 3)));
    const double steps = 16.0;
    test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
    readTransmittance(base);
    base.sampler = SamplerKind::Nearest;
    base.stepVoxels = 0.5;
    base.minTransmittance = 0.0;
    for (int decade = -12; decade <= 6; ++decade) {
        const double x = std::pow(10.0, decade);
        base.extinction = x / (base.stepVoxels * double(kDensity));
        const double total = steps * x;
        const double T = std::exp(-total), alpha = -std::expm1(-total);
        forEachZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " depth per step " + std::to_string(x);
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            const Pixel p = pixelAt(r.image, kCentre, kCentre);
            if (T >= FLT_MIN) {
                EXPECT_LE(relativeError(p.T, T), kFloatPixelTolerance) << what;
            } else {
                EXPECT_LE(p.T, FLT_MIN) << what;
            }
            if (T < kFlush) EXPECT_EQ(p.T, 0.0) << what;
            EXPECT_LE(relativeError(p.alpha, alpha), kFloatPixelTolerance) << what;
            if (s.dense) return;
            // Along the ray, in double: T is exp(-total) wherever a double holds it.
            const RayResult ray = expectMonotoneCentreRay(volume, s, what);
            if (T >= kFlush) {
                EXPECT_LE(relativeError(ray.T, T), kRayTolerance) << what;
            } else {
                EXPECT_EQ(ray.T, 0.0) << what;
            }
            EXPECT_LE(relativeError(ray.alpha, alpha), kRayTolerance) << what;
        });
    }
}

TEST(HardCases, ThickStepsThroughAnyTableKeepTransmittanceBetweenZeroAndOne)
{
    // The hot voxel is 100 times denser: the table spans its clamp, depth 40 per step, and
    // the box's steps fall where its chord (above the convex phi) overshoots most.
    const CoordBBox box({-2, -2, 0}, {2, 2, 7});
    auto grid = test::voxelBox(box, kDensity);
    grid->tree().setValueOn(Coord(2, 2, 3), 100.0f * kDensity);
    const DensityVolume volume = test::volumeOf(grid);
    const double steps = 16.0;
    test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
    readTransmittance(base);
    base.sampler = SamplerKind::Nearest;
    base.stepVoxels = 0.5;
    base.zeta = ZetaMode::Table;
    struct Case {
        int tableSize;
        double x;  ///< per-step depth where that table's chord is highest above 1 - e^-x
    };
    for (const Case c : {Case{1, 20.5128}, Case{16, 3.97359}, Case{256, 11.7974}, Case{4096, 18.7354}}) {
        base.tableSize = c.tableSize;
        base.extinction = c.x / (base.stepVoxels * double(kDensity));
        const double T = std::exp(-steps * c.x);
        for (const double minT : {0.0, 1e-6}) {
            base.minTransmittance = minT;
            for (const bool dense : {false, true}) {
                base.dense = dense;
                const std::string what = describe(base) + " size " + std::to_string(c.tableSize) + " depth " +
                                         std::to_string(c.x) + " minT " + std::to_string(minT);
                const RenderResult r = render(volume, base);
                expectSaneImage(r.image, what);
                const Pixel p = pixelAt(r.image, kCentre, kCentre);
                if (minT == 0.0 && T >= FLT_MIN) {
                    EXPECT_LE(relativeError(p.T, T), kFloatPixelTolerance) << what;
                }
                // Stopped (or not) once T < minT: all but that is opaque.
                EXPECT_GE(p.alpha, 1.0 - minT) << what;
            }
            base.dense = false;
            const RayResult ray = expectMonotoneCentreRay(volume, base, describe(base) + " size " +
                                                                            std::to_string(c.tableSize));
            if (minT == 0.0) EXPECT_LE(relativeError(ray.T, T), kRayTolerance) << "size " << c.tableSize;
        }
    }
}

TEST(HardCases, TinyTotalOpticalDepthKeepsAlphaRelativePrecision)
{
    const CoordBBox box({-2, -2, 0}, {2, 2, 7});
    const DensityVolume volume = test::volumeOf(boxWithHotVoxel(box, Coord(2, 2, 3)));
    const double total = 1e-9, length = 8.0;
    const double alpha = -std::expm1(-total);
    test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
    readTransmittance(base);
    base.sampler = SamplerKind::Nearest;
    base.extinction = total / (length * double(kDensity));
    // The premise: 1 - T from a float pixel is 0 here, so alpha is what must carry it.
    ASSERT_EQ(1.0f - float(std::exp(-total)), 0.0f);
    // A coarse table too: its chord errs by h^2/24 relative, with h = 3.7 x here (~1e-22).
    for (const int tableSize : {4096, 1}) {
        base.tableSize = tableSize;
        forEachZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " table size " + std::to_string(tableSize);
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            const Pixel p = pixelAt(r.image, kCentre, kCentre);
            EXPECT_LE(relativeError(p.alpha, alpha), kFloatPixelTolerance) << what;
            EXPECT_LE(relativeError(p.C, alpha), kFloatPixelTolerance) << what << ": Riemann's C is alpha times L";
            if (s.dense) return;
            const RayResult ray = expectMonotoneCentreRay(volume, s, what);
            EXPECT_LE(relativeError(ray.alpha, alpha), kRayTolerance) << what;
        });
    }
}

TEST(HardCases, TotalOpticalDepthOfAMillionLeavesNoTransmittance)
{
    const CoordBBox box({-2, -2, 0}, {1, 1, 3});
    const DensityVolume volume = test::volumeOf(test::voxelBox(box, kDensity));
    test::EaSettings base = lookDownZ(-0.5, -0.5, 30.0);
    readTransmittance(base);
    base.extinction = 1e6 / (4.0 * double(kDensity));
    // Many thin-ish steps, a few, and one tail step of depth 1e6 (the box is 4 voxels).
    for (const double step : {0.0625, 1.0, 50.0}) {
        for (const double minT : {0.0, 1e-6}) {
            base.stepVoxels = step;
            base.minTransmittance = minT;
            forEachSamplerZetaAndPath(base, [&](const test::EaSettings& s) {
                const std::string what = describe(s) + " minT " + std::to_string(minT);
                const RenderResult r = render(volume, s);
                expectSaneImage(r.image, what);
                const Pixel p = pixelAt(r.image, kCentre, kCentre);
                EXPECT_EQ(p.T, 0.0) << what;
                EXPECT_EQ(p.alpha, 1.0) << what;
                EXPECT_EQ(p.C, 1.0) << what;
                if (s.dense) return;
                const RayResult ray = expectMonotoneCentreRay(volume, s, what);
                if (minT > 0.0) {
                    EXPECT_TRUE(ray.terminated) << what;
                    EXPECT_LT(ray.T, minT) << what;
                } else {
                    EXPECT_EQ(ray.T, 0.0) << what;
                }
            });
        }
    }
}

/// Integration seconds of the fastest of kTimingRuns renders of each, interleaved.
std::pair<double, double>
fastestRenders(const DensityVolume& a, const test::EaSettings& sa, const DensityVolume& b, const test::EaSettings& sb)
{
    double ta = INFINITY, tb = INFINITY;
    for (int run = 0; run < kTimingRuns; ++run) {
        ta = std::min(ta, render(a, sa).stats.seconds);
        tb = std::min(tb, render(b, sb).stats.seconds);
    }
    return {ta, tb};
}

/// 32x32 rays down a 16 x 16 x 1024 voxel column, 2048 samples each, never stopping early.
test::EaSettings
columnSettings()
{
    test::EaSettings s = test::smallSettings(32, 32);
    s.camera.eye = Vec3d(7.5, 7.5, 1100.0);
    s.camera.lookat = Vec3d(7.5, 7.5, 0.0);
    s.camera.orthoWidth = 14.0;
    s.sampler = SamplerKind::Nearest;
    s.stepVoxels = 0.5;
    s.minTransmittance = 0.0;
    return s;
}
constexpr int kColumnLength = 1024;
const CoordBBox kColumn({0, 0, 0}, {15, 15, kColumnLength - 1});

TEST(HardCases, TransmittanceCrossingTheDenormalsDoesNotSlowTheRender)
{
    const DensityVolume volume = test::volumeOf(test::tileBox(kColumn, 1.0f));
    const double deep = 770.0, shallow = 10.0;
    // The premise: on this lattice exp(-depth) is denormal for a run of steps (depths 708
    // to 745), which T would step through without the flush.
    const double x = deep / (2.0 * kColumnLength);
    int denormalSteps = 0;
    for (int k = 1; k <= 2 * kColumnLength; ++k) {
        const double T = std::exp(-k * x);
        denormalSteps += T > 0.0 && T < DBL_MIN ? 1 : 0;
    }
    ASSERT_GT(denormalSteps, 50);
    for (const ZetaMode zeta : {ZetaMode::Exact, ZetaMode::Table}) {
        test::EaSettings sDeep = columnSettings(), sShallow = columnSettings();
        sDeep.zeta = sShallow.zeta = zeta;
        sDeep.extinction = deep / kColumnLength;
        sShallow.extinction = shallow / kColumnLength;
        const auto [tDeep, tShallow] = fastestRenders(volume, sDeep, volume, sShallow);
        const std::string what = describe(sDeep);
        const RenderResult r = render(volume, sDeep);
        EXPECT_EQ(r.stats.samples, render(volume, sShallow).stats.samples) << what;
        expectSaneImage(r.image, what);
        EXPECT_EQ(r.image.pixel(16, 16)[3], 1.0f) << what;
        const auto ray = pixelLattice(volume, sDeep, 16, 16);
        ASSERT_TRUE(ray);
        EXPECT_EQ(expectMonotoneAlong(*ray, SparseMarch(volume, sDeep), what, 64).T, 0.0) << what;
        EXPECT_LE(tDeep, kMaxDenormalSlowdown * tShallow) << what << ": depth " << deep << " took " << tDeep
                                                          << " s, depth " << shallow << " " << tShallow << " s";
        std::cout << "[ timing   ] " << what << ": depth " << deep << " " << tDeep << " s, depth " << shallow << " "
                  << tShallow << " s\n";
    }
}

TEST(HardCases, TransmittanceLingeringInTheDenormalRangeDoesNotSlowTheRender)
{
    // The first 16 voxels hold depth `front`, the other 1008 depth 10 in all: after a front
    // of 715, T would sink from e^-715 to e^-725, denormal all the way.
    auto column = [](double front) {
        auto grid = test::tileBox(CoordBBox({0, 0, 0}, {15, 15, kColumnLength - 17}), float(10.0 / 1008.0));
        grid->tree().fill(CoordBBox({0, 0, kColumnLength - 16}, {15, 15, kColumnLength - 1}), float(front / 16.0),
                          true);
        return test::volumeOf(grid);
    };
    const DensityVolume deep = column(715.0), shallow = column(10.0);
    ASSERT_LT(std::exp(-715.0), DBL_MIN);
    ASSERT_GT(std::exp(-725.0), 0.0);
    for (const ZetaMode zeta : {ZetaMode::Exact, ZetaMode::Table}) {
        test::EaSettings s = columnSettings();
        s.zeta = zeta;
        const auto [tDeep, tShallow] = fastestRenders(deep, s, shallow, s);
        const std::string what = describe(s);
        const RenderResult r = render(deep, s);
        expectSaneImage(r.image, what);
        EXPECT_EQ(r.stats.samples, render(shallow, s).stats.samples) << what;
        EXPECT_LE(tDeep, kMaxLingeringSlowdown * tShallow) << what << ": " << tDeep << " s against " << tShallow;
        std::cout << "[ timing   ] " << what << ": lingering " << tDeep << " s, normal " << tShallow << " s\n";
        const auto ray = pixelLattice(deep, s, 16, 16);
        ASSERT_TRUE(ray);
        const RayResult whole = expectMonotoneAlong(*ray, SparseMarch(deep, s), what, 64);
        EXPECT_EQ(whole.T, 0.0) << what;
    }
}

TEST(HardCases, MillionVoxelRayKeepsRoundingLevelPrecision)
{
    // A slab 128 x 128 voxels across, aligned to the 128^3 tiles of the lower internal
    // nodes, so fill stores it as one tile per 128 voxels of length (8 x 8 across would be
    // 16 leaf-sized tiles per 128, and the inactive slots around them take seconds to
    // scan). So thin that T stays O(1) over a million voxels; the hot voxel is off the ray.
    const float density = 5e-7f;
    const double sigma = 1.0;
    for (const int length : {10000, 100000, 1000000}) {
        auto grid = test::tileBox(CoordBBox({0, 0, 0}, {127, 127, length - 1}), density);
        grid->tree().setValueOn(Coord(127, 127, length / 2), kHotRatio * density);
        const DensityVolume volume = test::volumeOf(grid);
        test::EaSettings s = test::smallSettings(kImageSide, kImageSide);
        s.sampler = SamplerKind::Nearest;
        s.extinction = sigma;
        s.stepVoxels = 0.5;
        s.minTransmittance = 0.0;
        // Voxels [0, length - 1] own [-1/2, length - 1/2]: a chord of `length`.
        const double depth = sigma * double(density) * length;
        const double T = std::exp(-depth), alpha = -std::expm1(-depth);
        for (const ZetaMode zeta : {ZetaMode::Exact, ZetaMode::Table}) {
            s.zeta = zeta;
            const SparseMarch march(volume, s);
            for (const double dir : {1.0, -1.0}) {
                const std::string what = describe(s) + " length " + std::to_string(length) + " dir " +
                                         std::to_string(dir);
                const Vec3d entry(64.25, 63.75, dir > 0.0 ? -0.5 : length - 0.5);
                const RayLattice ray{entry, Vec3d(0.0, 0.0, dir), double(length), 0.5};
                const RayResult r = expectMonotoneAlong(ray, march, what, ray.fullSteps() / 4);
                EXPECT_LT(relativeError(r.T, T), kLongRayTolerance) << what;
                EXPECT_LT(relativeError(r.alpha, alpha), kLongRayTolerance) << what;
                EXPECT_LT(relativeError(r.C[1], alpha), kLongRayTolerance) << what;
            }
        }
        // Through the renderer (3 x 3 rays, a 4-voxel step to keep it quick).
        s.width = s.height = 3;
        s.stepVoxels = 4.0;
        s.camera.eye = Vec3d(63.5, 63.5, length + 20.0);
        s.camera.lookat = Vec3d(63.5, 63.5, 0.0);
        s.camera.orthoWidth = 3.0;
        readTransmittance(s);
        for (const ZetaMode zeta : {ZetaMode::Exact, ZetaMode::Table}) {
            s.zeta = zeta;
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, describe(s));
            const Pixel p = pixelAt(r.image, 1, 1);
            EXPECT_LE(relativeError(p.T, T), kFloatPixelTolerance) << describe(s) << " length " << length;
            EXPECT_LE(relativeError(p.alpha, alpha), kFloatPixelTolerance) << describe(s) << " length " << length;
        }
    }
}

/// @a grid with every active value moved by @a offset voxels (tiles as tiles).
openvdb::FloatGrid::Ptr
translated(const openvdb::FloatGrid& grid, const Coord& offset)
{
    auto out = openvdb::FloatGrid::create(grid.background());
    out->setTransform(grid.transform().copy());
    out->setGridClass(grid.getGridClass());
    out->setName(grid.getName());
    for (auto it = grid.tree().cbeginValueOn(); it; ++it) {
        CoordBBox box;
        it.getBoundingBox(box);
        box.translate(offset);
        if (it.isVoxelValue()) {
            out->tree().setValueOn(box.min(), *it);
        } else {
            out->tree().fill(box, *it, true);
        }
    }
    return out;
}

TEST(HardCases, GridAMillionVoxelsFromTheOriginRendersAsAtTheOrigin)
{
    const int offset = 1000000;  // a multiple of the leaf size, 8
    auto nearGrid = test::fogSphere(8.0f, openvdb::Vec3f(0.0f), 1.0f);
    auto farGrid = translated(*nearGrid, Coord(offset));
    const DensityVolume nearVolume = test::volumeOf(nearGrid), farVolume = test::volumeOf(farGrid);
    ASSERT_EQ(farVolume.valueVoxels().min(), nearVolume.valueVoxels().min() + Coord(offset));
    // Perspective, oblique: every ray has three non-zero components.
    test::EaSettings nearSettings = test::smallSettings(16, 12);
    nearSettings.camera.eye = Vec3d(23.0, 17.0, 31.0);
    nearSettings.camera.lookat = Vec3d(0.5, -0.25, 0.0);
    nearSettings.extinction = 0.4;
    test::EaSettings farSettings = nearSettings;
    farSettings.camera.eye = *nearSettings.camera.eye + Vec3d(offset);
    farSettings.camera.lookat = *nearSettings.camera.lookat + Vec3d(offset);
    double worst = 0.0;
    forEachSamplerZetaAndPath(nearSettings, [&](const test::EaSettings& n) {
        test::EaSettings f = farSettings;
        f.sampler = n.sampler;
        f.zeta = n.zeta;
        f.dense = n.dense;
        const RenderResult a = render(nearVolume, n), b = render(farVolume, f);
        expectSaneImage(a.image, describe(n) + " near");
        expectSaneImage(b.image, describe(n) + " far");
        const auto d = compareImages(a.image, b.image);
        EXPECT_LE(d.maxAbs, kImageTolerance) << describe(n) << ": " << d.describe();
        EXPECT_GT(channelMean(a.image, 3), 0.05) << describe(n) << ": the sphere must show";
        worst = std::max(worst, d.maxAbs);
        if (n.dense) return;
        const RayResult rn = expectMonotoneCentreRay(nearVolume, n, describe(n) + " near");
        const RayResult rf = expectMonotoneCentreRay(farVolume, f, describe(n) + " far");
        EXPECT_LE(std::abs(rn.T - rf.T), kImageTolerance) << describe(n);
    });
    std::cout << "[ far      ] worst per-channel difference " << worst << "\n";
}

TEST(HardCases, CameraInsideTheVolumeSeesBeerLambertToTheExit)
{
    const CoordBBox box({0, 0, 0}, {31, 31, 31});
    const DensityVolume volume = test::volumeOf(test::tileBox(box, kDensity));
    test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
    readTransmittance(base);
    base.extinction = 0.1;
    base.sampler = SamplerKind::Nearest;
    base.camera.eye = Vec3d(10.3, 12.7, 15.1);
    base.camera.lookat = Vec3d(25.0, 3.0, 28.0);
    for (const bool ortho : {false, true}) {
        // An orthographic camera takes no field of view (zeta refuses the pair).
        base.camera.fovDegrees = ortho ? std::nullopt : std::optional<double>(100.0);
        base.camera.orthoWidth = ortho ? std::optional<double>(6.0) : std::nullopt;
        for (const double step : {0.5, 0.7}) {
            base.stepVoxels = step;
            forEachZetaAndPath(base, [&](const test::EaSettings& s) {
                const std::string what = describe(s) + (ortho ? " ortho" : " perspective");
                EXPECT_EQ(expectBeerLambertPerPixel(volume, s, double(kDensity), what), kImageSide * kImageSide);
                const auto ray = pixelLattice(volume, s, kCentre, kCentre);
                ASSERT_TRUE(ray);
                EXPECT_EQ(ray->entry, *s.camera.eye) << what << ": the centre ray starts at the eye";
                if (step == 0.5 && !s.dense) expectMonotoneCentreRay(volume, s, what);
            });
            test::EaSettings t = base;
            t.sampler = SamplerKind::Trilinear;
            expectSparseMatchesDense(volume, t, describe(t) + " inside");
        }
    }
}

/// An orthographic camera looking along axis @a axis (sign @a sign) at @a target, 16 x 16
/// pixels over 16 voxels: pixel rays sit at target +- (k + 1/2), exactly.
test::EaSettings
lookAlongAxis(int axis, double sign, const Vec3d& target)
{
    test::EaSettings s = test::smallSettings(16, 16);
    Vec3d dir(0.0);
    dir[axis] = sign;
    s.camera.eye = target - dir * 40.0;
    s.camera.lookat = target;
    s.camera.up = axis == 1 ? Vec3d(0.0, 0.0, 1.0) : Vec3d(0.0, 1.0, 0.0);
    s.camera.orthoWidth = 16.0;
    return s;
}

/// The trilinear hat of a box [0, 15] along one axis: 1 on it, 0 from a voxel outside.
double
hat(double u)
{
    return std::clamp(std::min(u + 1.0, 16.0 - u), 0.0, 1.0);
}

TEST(HardCases, AxisRaysGrazingLeafAndTileFaces)
{
    // Two leaves a side, as voxels (8 leaves) or as tiles (8 leaf-sized tiles).
    const CoordBBox box({0, 0, 0}, {15, 15, 15});
    auto tiles = test::tileBox(box, kDensity);
    ASSERT_EQ(tiles->tree().leafCount(), 0u);
    const DensityVolume voxelVolume = test::volumeOf(test::voxelBox(box, kDensity)), tileVolume = test::volumeOf(tiles);
    for (const DensityVolume* volume : {&voxelVolume, &tileVolume}) {
        const std::string kind = volume == &tileVolume ? "tiles" : "voxels";
        for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
            // Nearest: rays on half-integers, the faces of what voxels own: the inner leaf
            // face 7.5, the outer faces -0.5 (inside) and 15.5 (outside). Trilinear: on
            // integers: the value planes 0 and 15, the support faces -1 and 16, leaf faces 8.
            const bool nearest = sampler == SamplerKind::Nearest;
            const double across = nearest ? 8.0 : 8.5, lower = nearest ? 0.0 : 0.5;
            for (int axis = 0; axis < 3; ++axis) {
                for (const double sign : {1.0, -1.0}) {
                    Vec3d target(across);
                    target[(axis + 1) % 3] = lower;
                    target[axis] = 7.5;
                    test::EaSettings base = lookAlongAxis(axis, sign, target);
                    readTransmittance(base);
                    base.sampler = sampler;
                    base.extinction = 0.1;
                    base.stepVoxels = 0.5;
                    forEachZetaAndPath(base, [&](const test::EaSettings& s) {
                        const std::string what = kind + " " + describe(s) + " axis " + std::to_string(axis) +
                                                 " sign " + std::to_string(sign);
                        const RenderResult r = render(*volume, s);
                        expectSaneImage(r.image, what);
                        const Camera camera = Camera::resolve(s.camera, volume->worldBounds(), 16, 16);
                        int inside = 0, outside = 0;
                        for (int j = 0; j < 16; ++j) {
                            for (int i = 0; i < 16; ++i) {
                                const Vec3d o = camera.ray(i, j).origin;
                                const double u = o[(axis + 1) % 3], v = o[(axis + 2) % 3];
                                ASSERT_EQ(u, std::round(2.0 * u) / 2.0) << what << ": rays on the half-voxel grid";
                                // Nearest: the chord is 16 if both u and v are owned by the box.
                                // Trilinear: the hats' product times 16 (plateau 14, two half
                                // ramps); the ramps' kinks sit on step boundaries, so the
                                // midpoint rule is exact.
                                auto owned = [](double w) { return nearestIndex(w) >= 0 && nearestIndex(w) <= 15; };
                                const double weight = nearest ? (owned(u) && owned(v) ? 1.0 : 0.0) : hat(u) * hat(v);
                                const double T = std::exp(-s.extinction * double(kDensity) * 16.0 * weight);
                                EXPECT_LE(relativeError(pixelAt(r.image, i, j).T, T), kFloatPixelTolerance)
                                    << what << " at " << u << ", " << v;
                                (weight > 0.0 ? inside : outside) += 1;
                            }
                        }
                        EXPECT_GT(inside, 0) << what;
                        EXPECT_GT(outside, 0) << what;
                        if (s.dense) return;
                        // Along the ray that grazes the inner leaf (or tile) face.
                        Vec3d o = *s.camera.eye;
                        o[(axis + 1) % 3] = nearest ? 7.5 : 8.0;
                        o[(axis + 2) % 3] = 3.0;
                        Vec3d d(0.0);
                        d[axis] = sign;
                        double t0, t1;
                        ASSERT_TRUE(clipToBox(o, d, supportBox(volume->valueVoxels(), sampler), t0, t1)) << what;
                        const RayResult g = expectMonotoneAlong(RayLattice{o + d * t0, d, t1 - t0, 0.5},
                                                                SparseMarch(*volume, s), what + " on the face");
                        EXPECT_LE(relativeError(g.T, std::exp(-s.extinction * double(kDensity) * 16.0)),
                                  kRayTolerance)
                            << what << " on the face";
                    });
                }
            }
        }
    }
}

TEST(HardCases, RaysTouchingOneVoxelCorner)
{
    const float density = 2.0f;
    const DensityVolume volume = test::volumeOf(test::voxelBox(CoordBBox(Coord(0), Coord(0)), density));
    for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        // The corner of the support box: [-1/2, 1/2]^3 nearest, [-1, 1]^3 trilinear. The
        // centre ray comes in along (3, -4, 5) through the lower corner: it enters the x and
        // z slabs there but leaves the y slab, so it touches that one point; the others
        // pass by or cut the corner.
        const double c = sampler == SamplerKind::Nearest ? -0.5 : -1.0;
        const Vec3d corner(c);
        test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
        readTransmittance(base);
        base.sampler = sampler;
        base.camera.eye = corner - Vec3d(3.0, -4.0, 5.0);
        base.camera.lookat = corner;
        base.camera.fovDegrees = 20.0;
        base.extinction = 0.6;
        base.stepVoxels = 0.25;
        forEachZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " corner";
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            const Pixel p = pixelAt(r.image, kCentre, kCentre);
            EXPECT_LE(p.alpha, kPointChordDepth) << what;
            EXPECT_GE(p.T, 1.0 - kPointChordDepth) << what;
            if (sampler == SamplerKind::Nearest) {
                EXPECT_GT(expectBeerLambertPerPixel(volume, s, double(density), what), 0)
                    << what << ": some rays cut the corner";
            }
        });
        expectSparseMatchesDense(volume, base, describe(base) + " corner");
        // From the corner along the diagonal to the opposite one.
        const Vec3d d = Vec3d(1.0, 1.0, 1.0).unit();
        const double length = -2.0 * c * std::sqrt(3.0);
        const RayResult diagonal = expectMonotoneAlong(RayLattice{corner, d, length, 0.25}, SparseMarch(volume, base),
                                                       describe(base) + " diagonal");
        EXPECT_LT(diagonal.T, 1.0) << describe(base) << ": the diagonal crosses the voxel";
        if (sampler == SamplerKind::Nearest) {
            EXPECT_LE(relativeError(diagonal.T, std::exp(-base.extinction * double(density) * length)), kRayTolerance);
        }
    }
}

TEST(HardCases, EmptyGridRendersTheBackground)
{
    test::initOpenVdb();
    auto fresh = openvdb::FloatGrid::create(0.0f);
    // A leaf allocated but holding only inactive background: still no value voxels.
    auto leafOnly = openvdb::FloatGrid::create(0.0f);
    leafOnly->tree().touchLeaf(Coord(3, 4, 5));
    ASSERT_EQ(leafOnly->tree().leafCount(), 1u);
    for (const auto& grid : {fresh, leafOnly}) {
        const DensityVolume volume = test::volumeOf(grid);
        ASSERT_TRUE(volume.valueVoxels().empty());
        for (const bool ortho : {false, true}) {
            test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
            base.background = Vec3d(0.25, 0.5, 0.125);
            base.camera.eye = Vec3d(1.0, 2.0, 10.0);
            base.camera.lookat = Vec3d(0.0);
            if (ortho) base.camera.orthoWidth = 4.0;
            forEachSamplerZetaAndPath(base, [&](const test::EaSettings& s) {
                const std::string what = describe(s) + (ortho ? " ortho" : " perspective");
                const RenderResult r = render(volume, s);
                expectSaneImage(r.image, what);
                EXPECT_EQ(r.stats.raysHit, 0u) << what;
                for (int j = 0; j < kImageSide; ++j) {
                    for (int i = 0; i < kImageSide; ++i) {
                        const float* px = r.image.pixel(i, j);
                        for (int c = 0; c < 3; ++c) ASSERT_EQ(px[c], float(s.background[c])) << what;
                        ASSERT_EQ(px[3], 0.0f) << what;
                    }
                }
                // A ray through where the leaf is: the walk finds nothing, T stays 1.
                const RayResult ray = expectMonotoneAlong(RayLattice{Vec3d(3.5, 4.5, -2.0), Vec3d(0, 0, 1), 16.0, 0.5},
                                                          SparseMarch(volume, s), what);
                EXPECT_EQ(ray.T, 1.0) << what;
            });
        }
    }
}

TEST(HardCases, SingleVoxelAndSingleTileGridsAreBeerLambertAlongEveryChord)
{
    auto tile = test::tileBox(CoordBBox(Coord(0), Coord(7)), kDensity);
    ASSERT_EQ(tile->tree().leafCount(), 0u);
    ASSERT_EQ(tile->tree().activeTileCount(), 1u);
    const DensityVolume voxelVolume = test::volumeOf(test::voxelBox(CoordBBox(Coord(0), Coord(0)), kDensity));
    const DensityVolume tileVolume = test::volumeOf(tile);
    for (const DensityVolume* volume : {&voxelVolume, &tileVolume}) {
        const std::string kind = volume == &voxelVolume ? "voxel" : "tile";
        const double size = volume == &voxelVolume ? 1.0 : 8.0;
        test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
        readTransmittance(base);
        base.sampler = SamplerKind::Nearest;
        base.extinction = 1.5 / size;
        // Oblique, from a corner's side: chords of every length, down to grazing.
        base.camera.eye = Vec3d(2.3, 1.7, 3.1) * size;
        base.camera.lookat = Vec3d(0.5 * size - 0.5);
        base.camera.fovDegrees = 35.0;
        for (const double step : {0.5, 0.3}) {
            base.stepVoxels = step;
            forEachZetaAndPath(base, [&](const test::EaSettings& s) {
                const std::string what = kind + " " + describe(s);
                const int hits = expectBeerLambertPerPixel(*volume, s, double(kDensity), what);
                EXPECT_GT(hits, 0) << what;
                EXPECT_LT(hits, kImageSide * kImageSide) << what << ": some rays must pass by";
                if (step == 0.5 && !s.dense) expectMonotoneCentreRay(*volume, s, what);
            });
            test::EaSettings t = base;
            t.sampler = SamplerKind::Trilinear;
            expectSparseMatchesDense(*volume, t, kind + " " + describe(t));
        }
    }
}

TEST(HardCases, StepLongerThanTheWholeGridIsOneTailStep)
{
    const CoordBBox box(Coord(0), Coord(3));
    const DensityVolume volume = test::volumeOf(test::voxelBox(box, kDensity));
    test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
    readTransmittance(base);
    base.sampler = SamplerKind::Nearest;
    base.camera.eye = Vec3d(9.0, 7.0, 11.0);
    base.camera.lookat = Vec3d(1.5);
    base.stepVoxels = 50.0;
    // Thin, and thick enough that the one step is opaque to float.
    for (const double extinction : {0.3, 30.0}) {
        base.extinction = extinction;
        forEachZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " extinction " + std::to_string(extinction);
            const int hits = expectBeerLambertPerPixel(volume, s, double(kDensity), what);
            EXPECT_GT(hits, 0) << what;
            const RenderResult r = render(volume, s);
            EXPECT_EQ(r.stats.samples, r.stats.raysHit) << what << ": one sample a ray, the tail's";
            if (!s.dense) {
                const RayResult ray = expectMonotoneCentreRay(volume, s, what);
                EXPECT_EQ(ray.samples, 1u) << what;
            }
        });
        test::EaSettings t = base;
        t.sampler = SamplerKind::Trilinear;
        expectSparseMatchesDense(volume, t, describe(t) + " step 50");
    }
}

TEST(HardCases, DenormalVoxelValuesStillAttenuate)
{
    const float value = 1e-40f;
    ASSERT_LT(value, FLT_MIN);
    ASSERT_GT(value, 0.0f);
    // Eight voxels deep, 5 x 5 across; the hot voxel makes the table tabulate them.
    const CoordBBox box({-2, -2, 0}, {2, 2, 7});
    auto grid = test::voxelBox(box, value);
    grid->tree().setValueOn(Coord(2, 2, 3), kHotRatio * value);
    const DensityVolume volume = test::volumeOf(grid);
    // Both samplers integrate value * 8 on the centre ray: nearest over the voxels it
    // owns, trilinear over the plateau and two half ramps (kinks on step boundaries).
    const double integral = double(value) * 8.0;
    test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
    readTransmittance(base);
    base.stepVoxels = 0.5;
    // An extinction that makes the depth 1e-9-ish, and 1: then alpha is itself a denormal float.
    for (const double extinction : {1e30, 1.0}) {
        base.extinction = extinction;
        const double alpha = -std::expm1(-extinction * integral);
        // The alpha a float pixel can hold: to a relative 1e-6, or to a denormal's spacing.
        const double denormalSpacing = std::numeric_limits<float>::denorm_min();
        const double tolerance = std::max(kFloatPixelTolerance * alpha, denormalSpacing);
        forEachSamplerZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " extinction " + std::to_string(extinction);
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            const Pixel p = pixelAt(r.image, kCentre, kCentre);
            EXPECT_GT(p.alpha, 0.0) << what << ": denormal voxels must not be read as 0";
            EXPECT_LE(std::abs(p.alpha - alpha), tolerance) << what;
            EXPECT_LE(relativeError(p.T, 1.0 - alpha), kFloatPixelTolerance) << what;
            if (s.dense) return;
            const RayResult ray = expectMonotoneCentreRay(volume, s, what);
            EXPECT_LE(relativeError(ray.alpha, alpha), kRayTolerance) << what;
        });
    }
}

TEST(HardCases, HalfStoredGridRendersItsHalfValues)
{
    // 0.35 is not a half; it comes back as the nearest one. 0.375 is one exactly.
    for (const float density : {0.35f, 0.375f}) {
        const CoordBBox box({-2, -2, 0}, {2, 2, 7});
        auto grid = boxWithHotVoxel(box, Coord(2, 2, 3), density);
        grid->setSaveFloatAsHalf(true);
        const std::string path = test::scratchFolder() + "/half.vdb";
        test::writeVdb(path, {grid});
        const DensityVolume volume = DensityVolume::load(path, "", BadVoxelPolicy::Refuse);
        const float half = float(openvdb::math::half(density));
        ASSERT_EQ(volume.grid().tree().getValue(Coord(0, 0, 4)), half);
        ASSERT_EQ(half == density, density == 0.375f) << "the premise about which values are halves";
        test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
        readTransmittance(base);
        base.extinction = 0.2;
        const double T = std::exp(-base.extinction * double(half) * 8.0);
        forEachSamplerZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " half of " + std::to_string(density);
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            EXPECT_LE(relativeError(pixelAt(r.image, kCentre, kCentre).T, T), kFloatPixelTolerance) << what;
            if (!s.dense) expectMonotoneCentreRay(volume, s, what);
        });
    }
}

TEST(HardCases, DoubleGridRendersItsFloatValues)
{
    test::initOpenVdb();
    const CoordBBox box({-2, -2, 0}, {2, 2, 7});
    // 0.35 as a double, whose float is what renders; 1e-40, a denormal float; 1e-300,
    // which is 0 as a float: a box that renders as nothing, and not as NaN.
    for (const double density : {0.35, 1e-40, 1e-300}) {
        auto grid = openvdb::DoubleGrid::create(0.0);
        grid->setName("density");
        grid->tree().fill(box, density, true);
        grid->tree().setValueOn(Coord(2, 2, 3), double(kHotRatio) * density);
        const DensityVolume volume = DensityVolume::fromGrid(grid, "double", BadVoxelPolicy::Refuse);
        const float asFloat = float(density);
        ASSERT_EQ(volume.grid().tree().getValue(Coord(0, 0, 4)), asFloat);
        test::EaSettings base = lookDownZ(0.0, 0.0, 30.0);
        readTransmittance(base);
        base.extinction = density == 0.35 ? 0.2 : 1e30;
        const double alpha = -std::expm1(-base.extinction * double(asFloat) * 8.0);
        forEachSamplerZetaAndPath(base, [&](const test::EaSettings& s) {
            const std::string what = describe(s) + " double " + std::to_string(density);
            const RenderResult r = render(volume, s);
            expectSaneImage(r.image, what);
            const Pixel p = pixelAt(r.image, kCentre, kCentre);
            EXPECT_LE(relativeError(p.T, 1.0 - alpha), kFloatPixelTolerance) << what;
            if (alpha > 0.0) {
                EXPECT_LE(relativeError(p.alpha, alpha), kFloatPixelTolerance) << what;
            } else {
                EXPECT_EQ(p.alpha, 0.0) << what;
            }
            if (!s.dense) expectMonotoneCentreRay(volume, s, what);
        });
    }
}

TEST(HardCases, SpanEndingExactlyOnASampleMatchesDenseAndClosedForm)
{
    // One leaf of voxels, z in [0, 7], and two marker voxels off the centre ray that
    // stretch the support box along z. With a step of 2 voxels the samples sit at odd
    // distances from the entry; the markers put the leaf's faces at odd distances too.
    // Nearest, looking down: entry z = 12.5, the leaf owns [-0.5, 7.5), met at t = 5 (a
    // sample reading z = 7.5, outside) to t = 13 (a sample reading z = -0.5, inside, on the
    // end of the half-open span); looking up, the same from the other side. Trilinear: the
    // leaf's support face (z = 8 looking down, z = -1 looking up) falls on a sample.
    auto grid = test::voxelBox(CoordBBox({0, 0, 0}, {7, 7, 7}), kDensity);
    grid->tree().setValueOn(Coord(20, 20, 12), kDensity);
    grid->tree().setValueOn(Coord(20, 20, -13), kDensity);
    const DensityVolume volume = test::volumeOf(grid);
    for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        for (const double sign : {-1.0, 1.0}) {
            test::EaSettings base = test::smallSettings(kImageSide, kImageSide);
            readTransmittance(base);
            base.sampler = sampler;
            base.camera.eye = Vec3d(3.0, 4.0, -40.0 * sign);
            base.camera.lookat = Vec3d(3.0, 4.0, 0.0);
            base.camera.orthoWidth = 2.0;
            base.stepVoxels = 2.0;
            base.extinction = 0.25;
            // Four samples of the leaf, each a step of 2: the integral 8 kDensity, exactly.
            const double T = std::exp(-base.extinction * double(kDensity) * 8.0);
            const std::string where = sign < 0.0 ? " looking down" : " looking up";
            for (const ZetaMode zeta : {ZetaMode::Table, ZetaMode::Exact}) {
                base.zeta = zeta;
                base.dense = false;
                const RenderResult sparse = render(volume, base);
                base.dense = true;
                const RenderResult dense = render(volume, base);
                base.dense = false;
                const std::string what = describe(base) + where;
                expectSaneImage(sparse.image, what);
                expectSaneImage(dense.image, what + " dense");
                EXPECT_EQ(sparse.image.rgba, dense.image.rgba) << what << ": the same samples, bit for bit";
                EXPECT_LE(relativeError(pixelAt(sparse.image, kCentre, kCentre).T, T), kFloatPixelTolerance) << what;
                const auto ray = pixelLattice(volume, base, kCentre, kCentre);
                ASSERT_TRUE(ray);
                const RayResult r = expectMonotoneAlong(*ray, SparseMarch(volume, base), what);
                EXPECT_LE(relativeError(r.T, T), kRayTolerance) << what;
            }
            // The premise, nearest: a span of the walk ends on sample 6 (t = 13), which
            // reads the leaf's voxel z = 0, and the sparse march takes it.
            if (sampler != SamplerKind::Nearest) continue;
            const auto ray = pixelLattice(volume, base, kCentre, kCentre);
            ASSERT_TRUE(ray);
            const SpanTopology topology(volume.grid(), sampler);
            SpanWalker walker(topology);
            walker.start(ray->entry, ray->dir, ray->length);
            const double tEdge = ray->dt * 6.5;
            bool endsOnSample = false, startsOnSample = false;
            while (auto span = walker.next()) {
                const double pad = SpanWalker::kSpanPaddingVoxels;
                endsOnSample = endsOnSample || std::abs(span->t1 - (sign < 0.0 ? tEdge : 21.0)) <= 2.0 * pad;
                startsOnSample = startsOnSample || std::abs(span->t0 - (sign < 0.0 ? 5.0 : tEdge)) <= 2.0 * pad;
            }
            EXPECT_TRUE(endsOnSample && startsOnSample) << "nearest" << where << ": the span must end on samples";
            std::vector<double> read;
            walker.start(ray->entry, ray->dir, ray->length);
            NearestSampler<TreeVoxels> nearest{TreeVoxels(volume.grid().tree())};
            marchRay<RiemannRule>(*ray, walker, [&](const Vec3d& p) {
                read.push_back(p[2]);
                return nearest(p);
            }, ExactZeta{}, EmissionAbsorption{});
            EXPECT_NE(std::find(read.begin(), read.end(), -0.5), read.end()) << "nearest" << where;
            EXPECT_NE(std::find(read.begin(), read.end(), 7.5), read.end()) << "nearest" << where;
        }
    }
}

} // namespace hard_cases_test
} // namespace zeta
