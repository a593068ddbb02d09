/// @file deep_pixel_test.cpp
/// @brief A ray's steps merged into its deep pixel: at most N samples, sorted and
/// non-overlapping with Z < ZBack, their composite the steps' own, each carrying at most its
/// share of the pixel's opacity and its first step's.

#include "render/deep_pixel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace zeta {
namespace deep_pixel_test {

/// @a n steps of half a unit from z = 10, with gaps, random opacity (some steps empty).
std::vector<DeepStep>
randomSteps(int n, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<DeepStep> steps;
    double z = 10.0;
    for (int k = 0; k < n; ++k) {
        if (u(rng) < 0.1) z += 3.0;  // a gap between spans
        const double alpha = u(rng) < 0.2 ? 0.0 : 0.2 * u(rng) * u(rng);
        const openvdb::Vec3d C = openvdb::Vec3d(0.5, 0.3, 0.2) * alpha + openvdb::Vec3d(0.01 * u(rng));
        steps.push_back(DeepStep{z, z + 0.5, C, alpha});
        z += 0.5;
    }
    return steps;
}

/// The steps' own composite, in double.
std::array<double, 4>
composite(const std::vector<DeepStep>& steps)
{
    std::array<double, 4> out{};
    double T = 1.0;
    for (const DeepStep& s : steps) {
        for (int c = 0; c < 3; ++c) out[c] += T * s.C[c];
        T *= 1.0 - s.alpha;
    }
    out[3] = 1.0 - T;
    return out;
}

TEST(DeepPixel, MergedSamplesFlattenToTheStepsCompositeWithinTheirBudget)
{
    for (const int n : {1, 7, 300}) {
        const std::vector<DeepStep> steps = randomSteps(n, std::uint64_t(n));
        const std::array<double, 4> want = composite(steps);
        for (const int budget : {1, 4, 32, 1000}) {
            std::vector<DeepSample> out;
            mergeDeepSteps(steps, budget, out);
            ASSERT_FALSE(out.empty()) << n << " steps, " << budget;
            EXPECT_LE(int(out.size()), budget);
            const std::array<double, 4> flat = flattenDeep(out);
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(flat[c], want[c], 1e-6) << n << " steps, N " << budget << ", " << c;
            double T = 1.0, maxStepShare = 0.0;
            for (const DeepStep& s : steps) {
                maxStepShare = std::max(maxStepShare, T * s.alpha);
                T *= 1.0 - s.alpha;
            }
            double front = 1.0;
            for (std::size_t i = 0; i < out.size(); ++i) {
                EXPECT_LT(out[i].Z, out[i].ZBack);
                if (i > 0) EXPECT_LE(out[i - 1].ZBack, out[i].Z) << "sorted, not overlapping";
                EXPECT_LE(front * out[i].A, (1.0 - T) / budget + maxStepShare + 1e-7) << "sample " << i;
                front *= 1.0 - out[i].A;
            }
        }
    }
}

TEST(DeepPixel, StepsThatAddNothingLeaveNoSamples)
{
    std::vector<DeepSample> out;
    mergeDeepSteps({{1.0, 2.0, openvdb::Vec3d(0.0), 0.0}, {2.0, 3.0, openvdb::Vec3d(0.0), 0.0}}, 32, out);
    EXPECT_TRUE(out.empty());
    mergeDeepSteps({}, 32, out);
    EXPECT_TRUE(out.empty());
}

TEST(DeepPixel, EmissionWithoutOpacityMergesInEqualRuns)
{
    std::vector<DeepStep> steps;
    for (int k = 0; k < 10; ++k) steps.push_back(DeepStep{double(k), double(k + 1), openvdb::Vec3d(0.1), 0.0});
    std::vector<DeepSample> out;
    mergeDeepSteps(steps, 4, out);
    ASSERT_EQ(out.size(), 4u);
    EXPECT_FLOAT_EQ(out[0].R, 0.3f);
    EXPECT_FLOAT_EQ(out[3].R, 0.1f);
    EXPECT_FLOAT_EQ(float(flattenDeep(out)[0]), 1.0f);
}

TEST(DeepPixel, FarStepsStayOrderedInFloat)
{
    // Steps a thousandth apart at 1e5: closer than a float can tell.
    std::vector<DeepStep> steps;
    for (int k = 0; k < 8; ++k) steps.push_back(DeepStep{1e5 + 1e-3 * k, 1e5 + 1e-3 * (k + 1), openvdb::Vec3d(0.1), 0.1});
    std::vector<DeepSample> out;
    mergeDeepSteps(steps, 100, out);
    ASSERT_EQ(out.size(), 8u);
    for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_LT(out[i].Z, out[i].ZBack);
        if (i > 0) EXPECT_LE(out[i - 1].ZBack, out[i].Z);
    }
}

} // namespace deep_pixel_test
} // namespace zeta
