/// LightColumns against a fine march: no point of a ray past exitTime lies in a block of
/// the tree, for rays from inside and outside volumes of leaves and of tiles, along the axes
/// (components +0 and -0), diagonally, and grazing a block's silhouette.

#include "core/convention.h"
#include "support/test_volumes.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/light_columns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zeta {
namespace light_columns_test {

using openvdb::Vec3d;

/// March step of the check, voxels: a quarter of a voxel finds any block a ray crosses.
constexpr double kCheckStep = 0.25;

/// Blocks the ray from @a p along @a dir meets past exitTime (up to @a length voxels).
int
blocksPastTheExit(const LeafOccupancy& occupancy, const LightColumns& columns, const Vec3d& p, const Vec3d& dir,
                  double length)
{
    const double exit = columns.exitTime(p);
    int found = 0;
    for (double t = std::max(0.0, exit); t <= length; t += kCheckStep) {
        if (occupancy.occupied(trilinearCell(p + t * dir))) ++found;
    }
    return found;
}

void
expectNoBlockPastTheExit(const openvdb::FloatGrid& grid, unsigned seed)
{
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox().expandBy(8), wide = box.expandBy(40);
    const LeafOccupancy occupancy(grid.tree(), wide);
    ASSERT_TRUE(occupancy.valid());
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int ended = 0;
    for (int n = 0; n < 400; ++n) {
        Vec3d dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        if (n % 5 == 0) dir[n % 3] = (n % 2) ? 0.0 : -0.0;
        if (n % 7 == 0) dir = Vec3d(0.0, n % 2 ? -1.0 : 1.0, -0.0);
        if (dir.lengthSqr() == 0.0) continue;
        dir = dir.unit();
        const LightColumns columns(grid.tree(), dir);
        ASSERT_TRUE(columns.valid());
        for (int m = 0; m < 20; ++m) {
            Vec3d p;
            for (int a = 0; a < 3; ++a) p[a] = wide.min()[a] + u(rng) * (wide.max()[a] - wide.min()[a]);
            const double length = 2.0 * (wide.max() - wide.min()).asVec3d().length();
            EXPECT_EQ(blocksPastTheExit(occupancy, columns, p, dir, length), 0) << "p " << p << " dir " << dir;
            if (columns.exitTime(p) < length) ++ended;
        }
    }
    EXPECT_GT(ended, 1000) << "most rays must end before the check's length";
}

TEST(LightColumns, NoBlockLiesPastTheExitInAVolumeOfLeaves)
{
    test::initOpenVdb();
    expectNoBlockPastTheExit(*test::sparseIslands(3, 12, 200), 1);
}

TEST(LightColumns, NoBlockLiesPastTheExitInAVolumeOfTiles)
{
    test::initOpenVdb();
    expectNoBlockPastTheExit(*test::tileBox(openvdb::CoordBBox(openvdb::Coord(-64), openvdb::Coord(63)), 1.0f), 2);
}

TEST(LightColumns, ARayGrazingABlocksSilhouetteStillFindsIt)
{
    test::initOpenVdb();
    // One block, [0, 8]^3; rays along +z through its edges and corners, and just outside.
    const auto grid = test::voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(7)), 1.0f);
    const LightColumns columns(grid->tree(), Vec3d(0.0, -0.0, 1.0));
    for (const double x : {0.0, 8.0, 4.0}) {
        for (const double y : {0.0, 8.0, 4.0}) {
            // From below the block, its top face is 8 + 20 voxels away.
            EXPECT_GE(columns.exitTime(Vec3d(x, y, -20.0)), 28.0) << x << " " << y;
        }
    }
    EXPECT_LT(columns.exitTime(Vec3d(-30.0, 4.0, -20.0)), 0.0) << "a column far beside the block holds none";
}

TEST(LightColumns, ExitsAreTheFarthestBlockAlongTheDirection)
{
    test::initOpenVdb();
    // Two blocks on the z axis; from below both, the exit is past the upper one, from
    // between them past it too, and from above both there is nothing left.
    auto grid = test::voxelBox(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(7)), 1.0f);
    grid->tree().setValueOn(openvdb::Coord(0, 0, 40), 1.0f);
    const LightColumns columns(grid->tree(), Vec3d(0.0, 0.0, 2.0));
    EXPECT_NEAR(columns.exitTime(Vec3d(4.0, 4.0, -10.0)), 58.0, 1e-2);
    EXPECT_NEAR(columns.exitTime(Vec3d(4.0, 4.0, 20.0)), 28.0, 1e-2);
    EXPECT_LT(columns.exitTime(Vec3d(4.0, 4.0, 60.0)), 0.0);
}

TEST(LightColumns, AnEmptyTreeMakesNoColumns)
{
    test::initOpenVdb();
    const openvdb::FloatGrid empty;
    EXPECT_FALSE(LightColumns(empty.tree(), Vec3d(1.0, 0.0, 0.0)).valid());
}

} // namespace light_columns_test
} // namespace zeta
