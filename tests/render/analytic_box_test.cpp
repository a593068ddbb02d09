/// Constant-density boxes through zeta::render, against closed forms: Beer-Lambert for the
/// nearest sampler, the midpoint rule's error bound for trilinear ramps, and the emission
/// of both quadrature rules.

#include "support/render_helpers.h"
#include "support/test_volumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace zeta {
namespace analytic_box_test {

/// Odd, so the centre pixel's ray passes through the eye exactly (screen coordinate 0).
constexpr int kImageSide = 9;
constexpr int kCentre = kImageSide / 2;

/// Pixels are float: ~6e-8 relative per channel, and T = 1 - alpha scales alpha's rounding
/// by alpha / T (at most ~3 for the depths used here). 1e-6 covers that with margin.
constexpr double kFloatPixelTolerance = 1e-6;

/// @brief The midpoint rule's error for one kink (a jump kappa in the slope) inside a step
/// of length D, at distance delta from the step's midpoint, is kappa (D/2 - |delta|)^2 / 2:
/// the linear part integrates exactly, the kink's ramp leaves that. It peaks at
/// kappa D^2 / 8 when the kink sits on the midpoint; errors of separate kinks add.
constexpr double kMidpointKinkFactor = 1.0 / 8.0;

/// The same box far from the origin must give the same centre pixel: double positions
/// lose ~1e-11 voxels at 1e5, far below float pixels; float positions would lose 6e-3.
constexpr double kFarFromOriginTolerance = 1e-9;

/// Index offset of the far box, in voxels (a multiple of the leaf size, 8).
constexpr int kFarOffset = 100000;

/// The Max rule overestimates by about x/2 per step; here x >= 0.03, so a bias under this
/// would mean it is not applied.
constexpr double kMaxRuleMinimumBias = 1e-3;

/// A box of 10 voxels along z, [2, 11], and an xy extent with integer centre (0, 1).
const openvdb::CoordBBox kBox({-4, -3, 2}, {4, 5, 11});
constexpr float kDensity = 0.35f;
/// Extinction times the box length (in voxels) times kDensity: an optical depth of 1.05.
constexpr double kExtinctionPerVoxel = 0.3;

/// Steps in voxels: dividing the box length or not, and one longer than the box.
constexpr double kSteps[] = {0.5, 1.0, 0.3, 0.7, 3.0, 12.0};

/// The box plus a voxel of twice its density beside it, in the same z range but far from
/// the centre ray: the table then tabulates the box's per-step depth instead of sending it
/// to the exact branch (where x equals the table's maxDepth).
openvdb::FloatGrid::Ptr
boxWithHotVoxel(double voxel, const openvdb::Coord& offset = openvdb::Coord(0))
{
    openvdb::CoordBBox box = kBox;
    box.translate(offset);
    auto grid = test::voxelBox(box, kDensity, voxel);
    grid->tree().setValueOn(openvdb::Coord(30, 1, 5) + offset, 2.0f * kDensity);
    return grid;
}

/// An orthographic camera looking along -z through the centre of @a box's xy extent.
test::EaSettings
lookDownZ(const openvdb::CoordBBox& box, double voxel)
{
    test::EaSettings s = test::smallSettings(kImageSide, kImageSide);
    const openvdb::Vec3d centre = box.getCenter() * voxel;
    s.camera.eye = openvdb::Vec3d(centre[0], centre[1], (box.max()[2] + 20) * voxel);
    s.camera.lookat = centre;
    s.camera.orthoWidth = 2.0 * voxel;
    s.extinction = kExtinctionPerVoxel / voxel;
    return s;
}

struct CentrePixel {
    openvdb::Vec3d rgb;
    double alpha;
    RenderStats stats;
    double T() const { return 1.0 - alpha; }
    /// The optical depth the centre ray accumulated.
    double depth() const { return -std::log(T()); }
};

CentrePixel
renderCentre(const DensityVolume& volume, const test::EaSettings& s)
{
    const RenderResult r = render(volume, s);
    const float* px = r.image.pixel(kCentre, kCentre);
    return {openvdb::Vec3d(px[0], px[1], px[2]), double(px[3]), r.stats};
}

using test::describe;
using test::forEachZetaAndPath;
using test::relativeError;

/// Box length along z under the nearest convention: voxels [a, b] own [a - 1/2, b + 1/2].
double
nearestLength(const openvdb::CoordBBox& box, double voxel)
{
    return voxel * double(box.max()[2] - box.min()[2] + 1);
}

TEST(AnalyticBox, NearestTransmittanceIsBeerLambert)
{
    for (const double voxel : {1.0, 0.5}) {
        const DensityVolume volume = test::volumeOf(boxWithHotVoxel(voxel));
        test::EaSettings s = lookDownZ(kBox, voxel);
        s.sampler = SamplerKind::Nearest;
        const double T = std::exp(-s.extinction * double(kDensity) * nearestLength(kBox, voxel));
        for (const double step : kSteps) {
            s.stepVoxels = step;
            forEachZetaAndPath(s, [&](const test::EaSettings& v) {
                const CentrePixel p = renderCentre(volume, v);
                EXPECT_LT(relativeError(p.T(), T), kFloatPixelTolerance) << describe(v) << " voxel " << voxel;
            });
        }
    }
}

/// Trilinear density along the centre ray at index z: kDensity on [a, b], ramping
/// linearly to 0 over the voxel outside each face.
double
trilinearProfile(double z, const openvdb::CoordBBox& box)
{
    const double a = box.min()[2], b = box.max()[2];
    return double(kDensity) * std::clamp(std::min(z - (a - 1.0), (b + 1.0) - z), 0.0, 1.0);
}

/// What the midpoint rule gives for trilinearProfile on the renderer's lattice: from the
/// support box face z = b + 1, full steps, then the tail at its own midpoint.
double
midpointDepth(const openvdb::CoordBBox& box, double voxel, const test::EaSettings& s)
{
    const double length = voxel * double(box.max()[2] - box.min()[2] + 2), dt = s.stepVoxels * voxel;
    const auto K = std::int64_t(std::floor(length / dt));
    auto densityAt = [&](double t) { return trilinearProfile(double(box.max()[2]) + 1.0 - t / voxel, box); };
    double sum = 0.0;
    for (std::int64_t k = 0; k < K; ++k) sum += dt * densityAt((double(k) + 0.5) * dt);
    const double tail = length - double(K) * dt;
    if (tail > 0.0) sum += tail * densityAt(double(K) * dt + 0.5 * tail);
    return s.extinction * sum;
}

TEST(AnalyticBox, TrilinearWithinMidpointRuleBound)
{
    for (const double voxel : {1.0, 0.5}) {
        const DensityVolume volume = test::volumeOf(boxWithHotVoxel(voxel));
        test::EaSettings s = lookDownZ(kBox, voxel);
        s.sampler = SamplerKind::Trilinear;
        // The two unit ramps integrate to kDensity / 2 each: the integral is the nearest one.
        const double exact = s.extinction * double(kDensity) * nearestLength(kBox, voxel);
        // Two kinks where the ramps meet the plateau, each a slope jump of kDensity per voxel.
        const double kink = double(kDensity) / voxel;
        forEachZetaAndPath(s, [&](test::EaSettings v) {
            double previousError = INFINITY;
            // Steps that put the kinks off the step boundaries, so the error is not zero.
            for (const double step : {0.3, 0.15, 0.075}) {
                v.stepVoxels = step;
                const double dt = step * voxel;
                const double bound = v.extinction * 2.0 * kink * kMidpointKinkFactor * dt * dt;
                const CentrePixel p = renderCentre(volume, v);
                const double error = std::abs(p.depth() - exact);
                EXPECT_LE(error, bound + kFloatPixelTolerance) << describe(v) << " voxel " << voxel;
                EXPECT_LT(error, previousError) << describe(v) << ": halving the step must reduce the error";
                // Where the error comes from: the rule's own answer on the ramp profile.
                EXPECT_LT(relativeError(p.T(), std::exp(-midpointDepth(kBox, voxel, v))), kFloatPixelTolerance)
                    << describe(v) << " voxel " << voxel;
                previousError = error;
            }
        });
    }
}

TEST(AnalyticBox, RiemannEmissionIsExactForAnyStep)
{
    const DensityVolume volume = test::volumeOf(boxWithHotVoxel(1.0));
    test::EaSettings s = lookDownZ(kBox, 1.0);
    s.sampler = SamplerKind::Nearest;
    s.quadrature = Quadrature::Riemann;
    s.emission = openvdb::Vec3d(0.8, 1.5, 2.0);
    s.background = openvdb::Vec3d(0.25, 0.5, 0.125);
    const double T = std::exp(-s.extinction * double(kDensity) * nearestLength(kBox, 1.0));
    for (const double step : kSteps) {
        s.stepVoxels = step;
        forEachZetaAndPath(s, [&](const test::EaSettings& v) {
            const CentrePixel p = renderCentre(volume, v);
            for (int c = 0; c < 3; ++c) {
                const double expected = v.emission[c] * (1.0 - T) + v.background[c] * T;
                EXPECT_LT(relativeError(p.rgb[c], expected), kFloatPixelTolerance) << describe(v) << " channel " << c;
            }
        });
    }
}

TEST(AnalyticBox, MaxEmissionIsTheGeometricSeriesOfItsSteps)
{
    const DensityVolume volume = test::volumeOf(boxWithHotVoxel(1.0));
    test::EaSettings s = lookDownZ(kBox, 1.0);
    s.sampler = SamplerKind::Nearest;
    s.emission = openvdb::Vec3d(0.8, 1.5, 2.0);
    s.background = openvdb::Vec3d(0.25, 0.5, 0.125);
    const double length = nearestLength(kBox, 1.0), sigma = s.extinction * double(kDensity);
    for (const double step : kSteps) {
        s.stepVoxels = step;
        // n full steps of depth x, then the tail: C = L [x (1 - zeta^n) / (1 - zeta) + zeta^n x_tail].
        const double n = std::floor(length / step), x = sigma * step, zeta = std::exp(-x);
        const double xTail = sigma * (length - n * step), zetaN = std::exp(-x * n);
        const double weight = x * (1.0 - zetaN) / (1.0 - zeta) + zetaN * xTail;
        const double T = std::exp(-sigma * length);
        forEachZetaAndPath(s, [&](test::EaSettings v) {
            v.quadrature = Quadrature::Max;
            const CentrePixel max = renderCentre(volume, v);
            v.quadrature = Quadrature::Riemann;
            const CentrePixel riemann = renderCentre(volume, v);
            for (int c = 0; c < 3; ++c) {
                const double expected = v.emission[c] * weight + v.background[c] * T;
                EXPECT_LT(relativeError(max.rgb[c], expected), kFloatPixelTolerance) << describe(v) << " channel " << c;
                EXPECT_GT(relativeError(max.rgb[c], riemann.rgb[c]), kMaxRuleMinimumBias) << describe(v);
            }
            EXPECT_EQ(max.alpha, riemann.alpha) << describe(v) << ": the rules differ only in the source term";
        });
    }
}

TEST(AnalyticBox, TilesOnlyVolumeMatchesTheClosedForm)
{
    const openvdb::CoordBBox box({0, 0, 0}, {31, 31, 31});
    const float density = 0.03f;
    auto grid = test::tileBox(box, density);
    ASSERT_EQ(grid->tree().leafCount(), 0u);
    const DensityVolume volume = test::volumeOf(grid);
    test::EaSettings s = lookDownZ(box, 1.0);
    s.extinction = 1.0;
    s.emission = openvdb::Vec3d(0.8, 1.5, 2.0);
    s.background = openvdb::Vec3d(0.25, 0.5, 0.125);
    s.sampler = SamplerKind::Nearest;
    const double T = std::exp(-s.extinction * double(density) * nearestLength(box, 1.0));
    for (const double step : {0.5, 0.7, 5.0}) {
        s.stepVoxels = step;
        forEachZetaAndPath(s, [&](const test::EaSettings& v) {
            const CentrePixel p = renderCentre(volume, v);
            EXPECT_LT(relativeError(p.T(), T), kFloatPixelTolerance) << describe(v);
            for (int c = 0; c < 3; ++c) {
                const double expected = v.emission[c] * (1.0 - T) + v.background[c] * T;
                EXPECT_LT(relativeError(p.rgb[c], expected), kFloatPixelTolerance) << describe(v) << " channel " << c;
            }
        });
    }
}

TEST(AnalyticBox, FarFromOriginGivesTheSameCentrePixel)
{
    const openvdb::Coord offset(kFarOffset);
    const DensityVolume nearVolume = test::volumeOf(boxWithHotVoxel(1.0));
    const DensityVolume farVolume = test::volumeOf(boxWithHotVoxel(1.0, offset));
    openvdb::CoordBBox farBox = kBox;
    farBox.translate(offset);
    test::EaSettings nearSettings = lookDownZ(kBox, 1.0), farSettings = lookDownZ(farBox, 1.0);
    for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        for (const double step : {0.5, 0.3}) {
            nearSettings.sampler = farSettings.sampler = sampler;
            nearSettings.stepVoxels = farSettings.stepVoxels = step;
            forEachZetaAndPath(nearSettings, [&](const test::EaSettings& v) {
                test::EaSettings f = farSettings;
                f.zeta = v.zeta;
                f.dense = v.dense;
                const CentrePixel nearPixel = renderCentre(nearVolume, v), farPixel = renderCentre(farVolume, f);
                EXPECT_GT(nearPixel.alpha, 0.5) << describe(v) << ": the box must show";
                EXPECT_LE(relativeError(farPixel.alpha, nearPixel.alpha), kFarFromOriginTolerance) << describe(v);
                for (int c = 0; c < 3; ++c) {
                    EXPECT_LE(relativeError(farPixel.rgb[c], nearPixel.rgb[c]), kFarFromOriginTolerance)
                        << describe(v) << " channel " << c;
                }
                EXPECT_EQ(farPixel.stats.samples, nearPixel.stats.samples) << describe(v);
            });
        }
    }
}

TEST(AnalyticBox, EmptyVolumeIsNeverHit)
{
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    const DensityVolume volume = test::volumeOf(grid);
    ASSERT_TRUE(volume.valueVoxels().empty());
    // Perspective: off-centre rays are oblique, so no slab is skipped for a zero direction.
    test::EaSettings s = test::smallSettings(kImageSide, kImageSide);
    s.background = openvdb::Vec3d(0.25, 0.5, 0.125);
    for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        s.sampler = sampler;
        forEachZetaAndPath(s, [&](const test::EaSettings& v) {
            const RenderResult r = render(volume, v);
            EXPECT_EQ(r.stats.raysHit, 0u) << describe(v);
            EXPECT_EQ(r.stats.boxLength, 0.0) << describe(v);
            for (int j = 0; j < kImageSide; ++j) {
                for (int i = 0; i < kImageSide; ++i) {
                    const float* px = r.image.pixel(i, j);
                    for (int c = 0; c < 3; ++c) ASSERT_EQ(px[c], float(v.background[c])) << describe(v);
                    ASSERT_EQ(px[3], 0.0f) << describe(v);
                }
            }
        });
    }
}

} // namespace analytic_box_test
} // namespace zeta
