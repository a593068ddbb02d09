/// Renders are bit-identical for any thread count: each pixel is integrated on its own.

#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <string>

namespace zeta {
namespace determinism_test {

/// Thread counts that split the tiles unevenly (the image has 5 x 4 = 20 tiles of 16 px).
constexpr int kThreadCounts[] = {1, 2, 3, 7};
/// TBB caps workers at the core count; lift the cap so 7 threads run on smaller machines too.
constexpr int kMaxThreads = 7;
constexpr int kWidth = 80, kHeight = 60;

/// Summed per thread, then across threads: the order of a floating-point sum may change
/// with the thread count, so only this much, ~ulps times the number of rays, may differ.
constexpr double kStatSumTolerance = 1e-12;

/// @param someTerminate whether some rays must stop early (so that path is compared too)
void
expectSameForAnyThreadCount(const DensityVolume& volume, test::EaSettings s, const std::string& what,
                            bool someTerminate)
{
    const tbb::global_control allowThreads(tbb::global_control::max_allowed_parallelism, kMaxThreads);
    for (const bool dense : {false, true}) {
        for (const SamplerKind sampler : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
            s.dense = dense;
            s.sampler = sampler;
            const std::string name = what + (sampler == SamplerKind::Nearest ? " nearest" : " trilinear") +
                                     (dense ? " dense" : " sparse");
            s.threads = kThreadCounts[0];
            const RenderResult reference = render(volume, s);
            // Not vacuous: the volume shows, so there is something to differ.
            ASSERT_GT(channelMean(reference.image, 3), 1e-3) << name << " renders empty";
            ASSERT_GT(reference.stats.samples, 0u) << name;
            if (someTerminate) {
                ASSERT_GT(reference.stats.terminated, 0u) << name;
            }
            for (const int threads : kThreadCounts) {
                s.threads = threads;
                const RenderResult r = render(volume, s);
                const std::string at = name + " threads " + std::to_string(threads);
                EXPECT_EQ(r.stats.threads, threads) << at;
                ASSERT_EQ(r.image.rgba.size(), reference.image.rgba.size()) << at;
                EXPECT_EQ(std::memcmp(r.image.rgba.data(), reference.image.rgba.data(),
                                      r.image.rgba.size() * sizeof(float)),
                          0)
                    << at << ": " << compareImages(r.image, reference.image).describe();
                EXPECT_EQ(r.stats.rays, reference.stats.rays) << at;
                EXPECT_EQ(r.stats.raysHit, reference.stats.raysHit) << at;
                EXPECT_EQ(r.stats.samples, reference.stats.samples) << at;
                EXPECT_EQ(r.stats.spans, reference.stats.spans) << at;
                EXPECT_EQ(r.stats.terminated, reference.stats.terminated) << at;
                EXPECT_NEAR(r.stats.boxLength, reference.stats.boxLength,
                            kStatSumTolerance * reference.stats.boxLength)
                    << at;
                EXPECT_NEAR(r.stats.spanLength, reference.stats.spanLength,
                            kStatSumTolerance * reference.stats.spanLength)
                    << at;
            }
        }
    }
}

TEST(Determinism, SparseIslandsAnyThreadCount)
{
    test::EaSettings s = test::smallSettings(kWidth, kHeight);
    s.extinction = 0.5;
    s.camera.eye = openvdb::Vec3d(200, 140, 260);
    expectSameForAnyThreadCount(test::volumeOf(test::sparseIslands(7)), s, "sparse islands", false);
}

TEST(Determinism, FogSphereAnyThreadCount)
{
    test::EaSettings s = test::smallSettings(kWidth, kHeight);
    // Optical depth ~6 through the middle: rays there stop early, those near the rim do not.
    s.extinction = 0.1;
    s.minTransmittance = 1e-2;
    expectSameForAnyThreadCount(test::volumeOf(test::fogSphere(30.0f, openvdb::Vec3f(5, -3, 2))), s, "fog sphere",
                                true);
}

} // namespace determinism_test
} // namespace zeta
