/// BlockDda steps through the same cubes at the same times as OpenVDB's math::DDA, bit for
/// bit, at every level LeafOccupancy walks: random rays, +-0 direction components, rays along
/// an axis, grazing a cube face, starting on a cube corner, and far from the origin.

#include "vdb/block_dda.h"

#include <gtest/gtest.h>
#include <openvdb/math/DDA.h>
#include <openvdb/math/Ray.h>

#include <random>
#include <string>

namespace zeta {
namespace block_dda_test {

using Ray = openvdb::math::Ray<double>;
using openvdb::Vec3d;

/// The most steps compared per ray: far more than any ray here takes.
constexpr int kMaxSteps = 100000;

/// Walks @a ray from t0 to t1 with both DDAs; expects the same cube, time and next time at
/// every step, and the same number of steps.
template <int Log2Dim>
void
expectSameWalk(const Ray& ray, const std::string& what)
{
    openvdb::math::DDA<Ray, Log2Dim> theirs(ray, ray.t0(), ray.t1());
    BlockDda<Ray, Log2Dim> mine(ray, ray.t0(), ray.t1());
    for (int n = 0; n < kMaxSteps; ++n) {
        ASSERT_EQ(mine.voxel(), theirs.voxel()) << what << ", step " << n;
        ASSERT_EQ(mine.time(), theirs.time()) << what << ", step " << n;
        ASSERT_EQ(mine.next(), theirs.next()) << what << ", step " << n;
        const bool more = theirs.step();
        ASSERT_EQ(mine.step(), more) << what << ", step " << n;
        if (!more) return;
    }
    FAIL() << what << ": more than " << kMaxSteps << " steps";
}

void
expectSameWalkAtEveryLevel(const Ray& ray, const std::string& what)
{
    expectSameWalk<3>(ray, what + " (8^3 blocks)");
    expectSameWalk<5>(ray, what + " (32^3 regions)");
    expectSameWalk<7>(ray, what + " (128^3 regions)");
}

TEST(BlockDda, RandomRaysStepLikeOpenVdbsDda)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-300.0, 300.0), dir(-1.0, 1.0), len(1.0, 900.0);
    for (int r = 0; r < 500; ++r) {
        Vec3d d(dir(rng), dir(rng), dir(rng));
        if (d.length() < 1e-3) continue;
        const Ray ray(Vec3d(pos(rng), pos(rng), pos(rng)), d.unit(), 0.0, len(rng));
        expectSameWalkAtEveryLevel(ray, "ray " + std::to_string(r));
    }
}

TEST(BlockDda, PlusAndMinusZeroDirectionComponents)
{
    for (const Vec3d& d : {Vec3d(1.0, 0.0, 0.0), Vec3d(-1.0, -0.0, 0.0), Vec3d(0.0, -0.0, -1.0),
                           Vec3d(-0.0, 1.0, -0.0), Vec3d(0.6, 0.0, -0.8), Vec3d(-0.0, -0.6, 0.8)}) {
        expectSameWalkAtEveryLevel(Ray(Vec3d(3.5, -7.25, 12.0), d, 0.0, 500.0), "axis-aligned");
    }
}

TEST(BlockDda, GrazingAFaceAndStartingOnACorner)
{
    // Along a cube face (y = 8 exactly) nearly parallel to it, and from a corner of every level.
    expectSameWalkAtEveryLevel(Ray(Vec3d(0.5, 8.0, 0.5), Vec3d(1.0, 1e-12, 0.3).unit(), 0.0, 400.0), "grazing");
    expectSameWalkAtEveryLevel(Ray(Vec3d(128.0, 128.0, 128.0), Vec3d(-1.0, 1.0, 1.0).unit(), 0.0, 400.0), "corner");
    expectSameWalkAtEveryLevel(Ray(Vec3d(0.0), Vec3d(1.0, 1.0, 1.0).unit(), 0.0, 400.0), "diagonal from the origin");
}

TEST(BlockDda, FarFromTheOrigin)
{
    expectSameWalkAtEveryLevel(Ray(Vec3d(1.0e6 + 0.3, -2.5e6, 7.7e5), Vec3d(0.2, -0.9, 0.4).unit(), 0.0, 700.0), "far");
}

} // namespace block_dda_test
} // namespace zeta
