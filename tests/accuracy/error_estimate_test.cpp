/// The Richardson error estimate agrees with the true error against the converged reference
/// within a factor of 2, and --tolerance picks a step that meets what was asked.

#include "accuracy/error_estimate.h"
#include "accuracy/reference.h"
#include "support/test_volumes.h"
#include "zeta/image_difference.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace zeta {
namespace error_estimate_test {

/// The promise: estimate and true error within this factor of each other.
constexpr double kEstimateFactor = 2.0;

/// RMS over pixels of the true error (max over RGBA, as the estimate is) against @a reference.
double
trueRmsError(const Image& image, const Image& reference)
{
    double sum = 0.0;
    const std::size_t pixels = image.rgba.size() / 4;
    for (std::size_t p = 0; p < pixels; ++p) {
        double d = 0.0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(double(image.rgba[p * 4 + c]) - reference.rgba[p * 4 + c]));
        sum += d * d;
    }
    return std::sqrt(sum / double(pixels));
}

void
expectEstimateWithinFactor(const DensityVolume& volume, test::EaSettings s, const std::string& what)
{
    s.minTransmittance = 0.0;
    s.zeta = ZetaMode::Exact;
    const ReferenceResult ref = renderReference(volume, s);
    for (const Quadrature q : {Quadrature::Riemann, Quadrature::Linear, Quadrature::Max}) {
        for (const double step : {1.0, 0.5}) {
            s.quadrature = q;
            s.stepVoxels = step;
            const EstimatedRender e = renderWithErrorEstimate(volume, s);
            const double truth = trueRmsError(e.render.image, ref.render.image);
            SCOPED_TRACE(what + " " + std::string(nameOf(q)) + " step " + std::to_string(step));
            ASSERT_GT(truth, 0.0);
            EXPECT_LE(e.rmsError, kEstimateFactor * truth) << "estimate " << e.rmsError << " truth " << truth;
            EXPECT_GE(e.rmsError, truth / kEstimateFactor) << "estimate " << e.rmsError << " truth " << truth;
        }
    }
}

TEST(ErrorEstimate, WithinFactorTwoOnAFogSphere)
{
    test::EaSettings s = test::smallSettings(24, 18);
    s.extinction = 0.08;
    expectEstimateWithinFactor(test::volumeOf(test::fogSphere(12.0f, openvdb::Vec3f(0.0f))), s, "fog sphere");
}

TEST(ErrorEstimate, WithinFactorTwoOnSmoke)
{
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/smoke1.vdb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    test::EaSettings s = test::smallSettings(24, 18);
    expectEstimateWithinFactor(DensityVolume::load(path, "", BadVoxelPolicy::Refuse), s, "smoke1");
}

TEST(ErrorEstimate, ExactRuleHasNoStepError)
{
    test::EaSettings s = test::smallSettings(16, 12);
    s.sampler = SamplerKind::Nearest;
    s.quadrature = Quadrature::Exact;
    const EstimatedRender e = renderWithErrorEstimate(test::volumeOf(test::sparseIslands(5)), s);
    EXPECT_EQ(e.order, 0);
    EXPECT_EQ(e.maxError, 0.0);
    ASSERT_EQ(e.render.image.layers.size(), 1u);
    EXPECT_EQ(e.render.image.layers[0].first, "error");
}

TEST(ErrorEstimate, ToleranceIsMetAndTheTrueErrorFollows)
{
    const DensityVolume volume = test::volumeOf(test::fogSphere(12.0f, openvdb::Vec3f(0.0f)));
    test::EaSettings s = test::smallSettings(24, 18);
    s.extinction = 0.08;
    s.minTransmittance = 0.0;
    s.zeta = ZetaMode::Exact;
    s.stepVoxels = 2.0;
    const ReferenceResult ref = renderReference(volume, s);
    for (const double tolerance : {1e-2, 1e-3, 1e-4}) {
        SCOPED_TRACE("tolerance " + std::to_string(tolerance));
        const EstimatedRender e = renderToTolerance(volume, s, tolerance);
        EXPECT_LE(e.maxError, tolerance);
        const double trueMax = compareImages(e.render.image, ref.render.image).maxAbs;
        EXPECT_LE(trueMax, kEstimateFactor * tolerance) << "step " << e.stepVoxels;
    }
}

} // namespace error_estimate_test
} // namespace zeta
