/// BrickRunSampler against the scalar trilinear stencils of the same bricks, sample for sample:
/// each SIMD form this CPU runs, on random rays and on the rays that pin its edge cases.

#include "integrate/depth_march.h"
#include "simd/simd_level.h"
#include "support/simd_forms.h"
#include "support/test_volumes.h"
#include "vdb/brick_run_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace zeta {
namespace brick_run_test {

/// What a SIMD sum may differ from the scalar one by: the same products, summed in another
/// order, so a few ulps of the sum.
constexpr double kSumTolerance = 1e-13;


/// A block of random values, 40^3 voxels from index -20: bricks on every side of the origin.
openvdb::FloatGrid::Ptr
randomBlock()
{
    auto grid = test::voxelBox(openvdb::CoordBBox({-20, -20, -20}, {19, 19, 19}), 0.0f);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(0.0f, 2.0f);
    for (auto it = grid->beginValueOn(); it; ++it) it.setValue(value(rng));
    return grid;
}

/// The scalar sum of samples [0, K) until it exceeds @a limit.
double
scalarSum(TrilinearSampler<BrickVoxels>& scalar, const RayLattice& ray, std::int64_t K, double limit,
          std::int64_t& taken)
{
    return sumSamples(scalar, ray, 0, K, limit, taken);
}

/// Every form's sum of @a ray against the scalar one, without a limit and with limits that
/// stop it after each of its first samples.
void
expectFormsMatchScalar(const LeafBricks& bricks, const RayLattice& ray, const std::string& what)
{
    const std::int64_t K = ray.fullSteps();
    ASSERT_GT(K, 0) << what;
    TrilinearSampler<BrickVoxels> scalar{BrickVoxels(bricks)};
    std::int64_t scalarTaken = 0;
    const double total = scalarSum(scalar, ray, K, std::numeric_limits<double>::infinity(), scalarTaken);
    ASSERT_GT(total, 0.0) << what;
    for (const SimdMode form : test::simdFormsOfThisCpu()) {
        BrickRunSampler simd(bricks, sumBrickRunFor(form));
        const std::string name = what + " (" + std::string(nameOf(form)) + ")";
        std::int64_t taken = 0;
        const double sum = simd.sumSamples(ray, 0, K, std::numeric_limits<double>::infinity(), taken);
        EXPECT_EQ(taken, K) << name;
        EXPECT_LE(std::abs(sum - total), kSumTolerance * total) << name;
        // Limits halfway between consecutive partial sums: the stop lands on the same sample.
        double partial = 0.0;
        for (std::int64_t k = 0; k < std::min<std::int64_t>(K, 40); ++k) {
            const double next = partial + scalar(ray.at(ray.sampleTime(k)));
            if (next - partial > 1e-3) {
                const double limit = 0.5 * (partial + next);
                std::int64_t t = 0, ts = 0;
                simd.sumSamples(ray, 0, K, limit, t);
                scalarSum(scalar, ray, K, limit, ts);
                EXPECT_EQ(t, ts) << name << ", limit after sample " << k;
            }
            partial = next;
        }
    }
}

class BrickRuns : public ::testing::Test {
protected:
    void SetUp() override
    {
        if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
        grid = randomBlock();
        bricks = std::make_unique<LeafBricks>(grid->tree());
        ASSERT_NE(bricks->table().entries, nullptr);
    }
    /// The lattice of the ray from @a entry along @a dir (normalized here) for @a length.
    static RayLattice lattice(const openvdb::Vec3d& entry, openvdb::Vec3d dir, double length, double dt = 0.5,
                              double offset = 0.5)
    {
        return RayLattice{entry, dir.unitSafe(), length, dt, offset};
    }
    openvdb::FloatGrid::Ptr grid;
    std::unique_ptr<LeafBricks> bricks;
};

TEST_F(BrickRuns, RandomRaysSumAsTheScalarStencils)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < 200; ++n) {
        const openvdb::Vec3d entry(15 * u(rng), 15 * u(rng), 15 * u(rng));
        const openvdb::Vec3d dir(u(rng), u(rng), u(rng));
        const double step = 0.1 + 0.9 * (u(rng) + 1.0);  // runs from a few samples to dozens
        expectFormsMatchScalar(*bricks, lattice(entry - dir.unitSafe() * 4.0, dir, 8.0 + 10.0 * (u(rng) + 1.0), step),
                               "random ray " + std::to_string(n));
    }
}

TEST_F(BrickRuns, AxisAlignedRaysWithSignedZeroDirections)
{
    // Zero components, +0 and -0, leave their axis's exit at infinity.
    for (const openvdb::Vec3d dir : {openvdb::Vec3d(1, 0, 0), openvdb::Vec3d(-1, -0.0, 0), openvdb::Vec3d(0, 1, -0.0),
                                     openvdb::Vec3d(-0.0, 0, -1), openvdb::Vec3d(0, -1, 0)}) {
        expectFormsMatchScalar(*bricks, lattice(openvdb::Vec3d(0.3, -2.7, 5.1) - dir * 15.0, dir, 30.0),
                               "axis ray " + std::to_string(dir[0]) + "," + std::to_string(dir[1]) + "," +
                                   std::to_string(dir[2]));
    }
}

TEST_F(BrickRuns, SamplesOnBlockFacesReadTheBrickTheyBelongTo)
{
    // Step 1 and offset 0 along x from x = -16: every sample sits on an integer x, every
    // eighth one on a block face, where rounding decides the block.
    expectFormsMatchScalar(*bricks, lattice(openvdb::Vec3d(-16, 0.5, -3.25), openvdb::Vec3d(1, 0, 0), 32.0, 1.0, 0.0),
                           "samples on the faces");
    // A ray through block corners, along the diagonal.
    expectFormsMatchScalar(*bricks, lattice(openvdb::Vec3d(-16, -16, -16), openvdb::Vec3d(1, 1, 1), 50.0, 0.5, 0.0),
                           "through the corners");
}

TEST_F(BrickRuns, GrazingRaysCrossBlocksInRunsOfOneSample)
{
    // Nearly along a block face: the ray hops between two blocks every few samples.
    expectFormsMatchScalar(*bricks, lattice(openvdb::Vec3d(-15, 8.0 - 1e-9, 2.5), openvdb::Vec3d(1, 1e-9, 0.05), 30.0),
                           "grazing a face");
}

TEST(BrickRunsOfDenormals, DenormalVoxelValuesCount)
{
    // Why no denormals-are-zero in the render threads (MXCSR DAZ): it would read these 1e-40f
    // voxels as 0 in the lanes' conversions, and HardCases.DenormalVoxelValuesStillAttenuate
    // needs them to attenuate. Each form must sum them as the scalar stencils do.
    if (test::simdFormsOfThisCpu().empty()) GTEST_SKIP() << "this CPU runs no SIMD form";
    auto grid = test::voxelBox(openvdb::CoordBBox({-20, -20, -20}, {19, 19, 19}), 1e-40f);
    const LeafBricks bricks(grid->tree());
    ASSERT_NE(bricks.table().entries, nullptr);
    const RayLattice ray{openvdb::Vec3d(-18.3, 0.4, -1.1), openvdb::Vec3d(1, 0.2, 0.1).unitSafe(), 30.0, 0.5, 0.5};
    expectFormsMatchScalar(bricks, ray, "denormal voxels");
}

} // namespace brick_run_test
} // namespace zeta
