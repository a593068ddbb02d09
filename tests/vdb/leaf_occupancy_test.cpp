/// LeafOccupancy::hits against OpenVDB's VolumeRayIntersector::hits: the same spans, to
/// rounding, for rays starting inside and outside volumes of leaves and of tiles, along the
/// axes (one direction component +0 or -0) and diagonally, and from block faces; and its
/// lattice walk, which passes over empty regions whole, against a test of every point.

#include "core/convention.h"
#include "support/test_volumes.h"
#include "vdb/leaf_occupancy.h"

#include <gtest/gtest.h>
#include <openvdb/tools/RayIntersector.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace zeta {
namespace leaf_occupancy_test {

using Ray = openvdb::math::Ray<double>;
using Intersector = openvdb::tools::VolumeRayIntersector<openvdb::FloatGrid>;
using openvdb::Vec3d;

/// Span ends computed by one DDA per ray against one per internal node: a few ulps of t.
constexpr double kSpanTimeTolerance = 1e-9;

/// Both span lists of @a ray, compared; returns how many spans there were.
std::size_t
expectSameSpans(Intersector& intersector, const LeafOccupancy& occupancy, Ray ray)
{
    std::vector<Ray::TimeSpan> theirs, ours;
    Ray clipped = ray;
    const bool hit = clipped.clip(intersector.bbox());
    EXPECT_EQ(intersector.setIndexRay(ray), hit);
    if (!hit) return 0;
    intersector.hits(theirs);
    occupancy.hits(clipped, ours);
    EXPECT_EQ(ours.size(), theirs.size()) << "eye " << ray.eye() << " dir " << ray.dir();
    for (std::size_t k = 0; k < std::min(ours.size(), theirs.size()); ++k) {
        EXPECT_NEAR(ours[k].t0, theirs[k].t0, kSpanTimeTolerance) << "span " << k << " eye " << ray.eye();
        EXPECT_NEAR(ours[k].t1, theirs[k].t1, kSpanTimeTolerance) << "span " << k << " eye " << ray.eye();
    }
    return theirs.size();
}

/// The centre of a random leaf of @a grid: rays aimed there cross a sparse volume.
Vec3d
randomLeafCentre(const openvdb::FloatGrid& grid, std::mt19937_64& rng)
{
    std::vector<Vec3d> centres;
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) centres.push_back(leaf->origin().asVec3d() + Vec3d(4.0));
    return centres[rng() % centres.size()];
}

void
expectSameSpansForRandomRays(const openvdb::FloatGrid& grid, unsigned seed, bool aimed = false)
{
    Intersector intersector(grid);
    const LeafOccupancy occupancy(grid.tree(), intersector.bbox());
    ASSERT_TRUE(occupancy.valid());
    const openvdb::CoordBBox box = intersector.bbox();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::size_t spans = 0;
    for (int n = 0; n < 3000; ++n) {
        // Eyes inside the box (shadow rays start at samples), some on block faces.
        Vec3d eye;
        for (int a = 0; a < 3; ++a) eye[a] = box.min()[a] + u(rng) * (box.max()[a] - box.min()[a]);
        if (n % 4 == 0) eye[n % 3] = 8.0 * std::floor(eye[n % 3] / 8.0);
        Vec3d dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        if (aimed && n % 2 == 0) dir = randomLeafCentre(grid, rng) - eye;
        if (n % 5 == 0) dir[n % 3] = (n % 2) ? 0.0 : -0.0;
        if (dir.lengthSqr() == 0.0) continue;
        spans += expectSameSpans(intersector, occupancy, Ray(eye, dir.unit()));
    }
    EXPECT_GT(spans, 300u) << "the rays must cross the volume";
}

TEST(LeafOccupancy, SpansEqualTheIntersectorsInAVolumeOfLeaves)
{
    test::initOpenVdb();
    expectSameSpansForRandomRays(*test::sparseIslands(5), 1);
}

TEST(LeafOccupancy, SpansEqualTheIntersectorsInAVolumeOfTiles)
{
    test::initOpenVdb();
    expectSameSpansForRandomRays(*test::fogSphere(40.0f, openvdb::Vec3f(5.0f, -3.0f, 2.0f)), 2);
}

TEST(LeafOccupancy, SpansEqualTheIntersectorsAcrossEmptyRegions)
{
    test::initOpenVdb();
    // Islands hundreds of voxels apart: most 32^3 regions between them hold no block.
    expectSameSpansForRandomRays(*test::sparseIslands(7, 10, 700), 3, /*aimed=*/true);
}

/// forEachOccupiedLatticePoint's points of @a ray against every lattice point tested alone.
void
expectTheLatticeWalkOfEveryPoint(const LeafOccupancy& occupancy, const Ray& ray, double h, double tEnd,
                                 std::size_t& points)
{
    std::vector<double> theirs, ours;
    for (double k = std::ceil(ray.t0() / h); k * h <= std::min(ray.t1(), tEnd); ++k) {
        if (occupancy.occupied(trilinearCell(ray(k * h)))) theirs.push_back(k);
    }
    occupancy.forEachOccupiedLatticePoint(ray, h, tEnd, [&](double k, const Vec3d& q, const openvdb::Coord& ijk) {
        EXPECT_EQ(q, ray(k * h));
        EXPECT_EQ(ijk, trilinearCell(q));
        ours.push_back(k);
        return true;
    });
    EXPECT_EQ(ours, theirs) << "eye " << ray.eye() << " dir " << ray.dir() << " h " << h;
    points += theirs.size();
}

TEST(LeafOccupancy, TheLatticeWalkFindsEveryPointInASetBlockAcrossEmptyRegions)
{
    test::initOpenVdb();
    const auto grid = test::sparseIslands(11, 14, 600);
    Intersector intersector(*grid);
    const LeafOccupancy occupancy(grid->tree(), intersector.bbox());
    ASSERT_TRUE(occupancy.valid());
    const openvdb::CoordBBox box = intersector.bbox();
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::size_t points = 0;
    for (int n = 0; n < 2000; ++n) {
        Vec3d eye;
        for (int a = 0; a < 3; ++a) eye[a] = box.min()[a] + u(rng) * (box.max()[a] - box.min()[a]);
        // Eyes on region faces, and directions along the axes (components +0 and -0).
        if (n % 4 == 0) eye[n % 3] = 32.0 * std::floor(eye[n % 3] / 32.0);
        Vec3d dir = n % 3 ? randomLeafCentre(*grid, rng) - eye : Vec3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        if (n % 5 == 0) dir[n % 3] = (n % 2) ? 0.0 : -0.0;
        if (n % 7 == 0) dir = Vec3d(n % 2 ? 1.0 : -1.0, 0.0, -0.0);
        if (dir.lengthSqr() == 0.0) continue;
        Ray ray(eye, dir.unit());
        if (!ray.clip(box)) continue;
        for (const double h : {0.5, 1.0, 3.0, 7.25}) {
            expectTheLatticeWalkOfEveryPoint(occupancy, ray, h, ray.t1(), points);
            expectTheLatticeWalkOfEveryPoint(occupancy, ray, h, 0.5 * ray.t1(), points);
        }
    }
    EXPECT_GT(points, 10000u) << "the rays must cross the islands";
}

TEST(LeafOccupancy, AxisAlignedRaysAlongBlockFacesAgree)
{
    test::initOpenVdb();
    const auto grid = test::tileBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(31)), 1.0f);
    Intersector intersector(*grid);
    const LeafOccupancy occupancy(grid->tree(), intersector.bbox());
    for (const double x : {0.0, 8.0, 16.0, 31.0}) {
        for (const Vec3d dir : {Vec3d(1, 0, 0), Vec3d(-1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -0.0, -1)}) {
            expectSameSpans(intersector, occupancy, Ray(Vec3d(x, 16.0, 8.0), dir));
        }
    }
}

TEST(LeafOccupancy, RefusesABoxTooLargeForItsBitmap)
{
    test::initOpenVdb();
    const auto grid = test::voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(3)), 1.0f);
    const openvdb::CoordBBox huge(openvdb::Coord(-2000000), openvdb::Coord(2000000));
    EXPECT_FALSE(LeafOccupancy(grid->tree(), huge).valid());
    EXPECT_FALSE(LeafOccupancy(grid->tree(), openvdb::CoordBBox()).valid());
}

} // namespace leaf_occupancy_test
} // namespace zeta
