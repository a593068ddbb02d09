/// The one index convention: voxel values at integer points, nearest ownership [i-1/2, i+1/2),
/// trilinear cells [i, i+1). Pinned on the functions of convention.h and through the samplers.

#include "core/convention.h"
#include "support/test_volumes.h"
#include "support/tree_voxels.h"
#include "support/ulp.h"
#include "vdb/dense_grid.h"
#include "vdb/samplers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>

namespace zeta {
namespace convention_test {

using openvdb::Coord;
using openvdb::Vec3d;

using test::above;
using test::below;

/// A distance below a half-integer face far above rounding at these magnitudes.
constexpr double kBelowFace = 1e-9;

/// The single value-carrying voxel of the sampler tests, and its value.
const Coord kVoxel(3, 4, 5);
constexpr float kVoxelValue = 1.0f;

openvdb::FloatGrid::Ptr
singleVoxel()
{
    return test::voxelBox(openvdb::CoordBBox(kVoxel, kVoxel), kVoxelValue);
}

TEST(Convention, FloorToIntIsFloorAtIntegersJustBelowThemAndForNegatives)
{
    for (int i = -1000; i <= 1000; ++i) {
        for (const double x : {double(i), below(double(i)), above(double(i)), i + 0.5, i - 0.25}) {
            ASSERT_EQ(floorToInt(x), int(std::floor(x))) << std::setprecision(17) << x;
        }
    }
    EXPECT_EQ(floorToInt(-0.0), 0);
    EXPECT_EQ(floorToInt(-1e-300), -1);
    // Far from the origin, where index coordinates of far-away grids live.
    for (const double x : {2.0e9, -2.0e9, below(-2.0e9), 1.5e9 + 0.5}) {
        EXPECT_EQ(floorToInt(x), int(std::floor(x))) << std::setprecision(17) << x;
    }
}

TEST(Convention, NearestVoxelChangesExactlyAtHalfIntegers)
{
    // The examples of the brief, one per axis so a swapped axis shows.
    EXPECT_EQ(nearestVoxel(Vec3d(0.4999, 0.5, -0.5)), Coord(0, 1, 0));
    EXPECT_EQ(nearestVoxel(Vec3d(-0.5000001, 0.0, 1.5)), Coord(-1, 0, 2));
    // On every half-integer i + 1/2 the owner changes from i to i+1.
    for (int i = -5; i <= 5; ++i) {
        const double face = i + 0.5;
        EXPECT_EQ(nearestVoxel(Vec3d(face)), Coord(i + 1)) << "face " << face;
        EXPECT_EQ(nearestVoxel(Vec3d(face - kBelowFace)), Coord(i)) << "below face " << face;
        EXPECT_EQ(nearestVoxel(Vec3d(double(i))), Coord(i)) << "voxel centre " << i;
    }
}

TEST(Convention, NearestVoxelDoesNotChangeOneDoubleBeforeHalfInteger)
{
    // The last double below each face still belongs to the voxel below. At 1/2 this is
    // 0.49999999999999994, where p + 1/2 rounds up to exactly 1 in double arithmetic.
    for (int i = -5; i <= 5; ++i) {
        const double p = below(i + 0.5);
        EXPECT_EQ(nearestVoxel(Vec3d(p)), Coord(i)) << "p = " << std::setprecision(17) << p;
    }
}

TEST(Convention, TrilinearCellFloorsIncludingNegatives)
{
    EXPECT_EQ(trilinearCell(Vec3d(0.75, -0.25, -1.0)), Coord(0, -1, -1));
    EXPECT_EQ(trilinearCell(Vec3d(below(-1.0), below(0.0), 2.0)), Coord(-2, -1, 2));
    // Both signed zeros are in cell 0.
    EXPECT_EQ(trilinearCell(Vec3d(0.0, -0.0, above(0.0))), Coord(0, 0, 0));
    for (int i = -5; i <= 5; ++i) {
        EXPECT_EQ(trilinearCell(Vec3d(double(i))), Coord(i)) << i;
        EXPECT_EQ(trilinearCell(Vec3d(below(double(i)))), Coord(i - 1)) << "just below " << i;
    }
}

TEST(Convention, SupportBoxPadsOneVoxelTrilinearHalfVoxelNearest)
{
    const openvdb::CoordBBox voxels(Coord(-2, 0, 3), Coord(4, 0, 9));
    const openvdb::BBoxd tri = supportBox(voxels, SamplerKind::Trilinear);
    EXPECT_EQ(tri.min(), Vec3d(-3.0, -1.0, 2.0));
    EXPECT_EQ(tri.max(), Vec3d(5.0, 1.0, 10.0));
    const openvdb::BBoxd nearest = supportBox(voxels, SamplerKind::Nearest);
    EXPECT_EQ(nearest.min(), Vec3d(-2.5, -0.5, 2.5));
    EXPECT_EQ(nearest.max(), Vec3d(4.5, 0.5, 9.5));
}

TEST(Convention, ValueCentreBoxIsTheNearestSupportLessItsHalfVoxelFringe)
{
    const openvdb::CoordBBox voxels(Coord(-2, 0, 3), Coord(4, 0, 9));
    const openvdb::BBoxd tri = supportBox(voxels, SamplerKind::Trilinear);
    EXPECT_EQ(valueCentreBox(tri, SamplerKind::Trilinear), tri);
    const openvdb::BBoxd centres = valueCentreBox(supportBox(voxels, SamplerKind::Nearest), SamplerKind::Nearest);
    EXPECT_EQ(centres.min(), voxels.min().asVec3d());
    EXPECT_EQ(centres.max(), voxels.max().asVec3d());
}

TEST(Convention, FilterRadiusIsTheSpanDilation)
{
    EXPECT_EQ(filterRadius(SamplerKind::Nearest), 0);
    EXPECT_EQ(filterRadius(SamplerKind::Trilinear), 1);
}

TEST(Convention, SpanWalkShiftMakesNearestOwnershipLeafAligned)
{
    EXPECT_EQ(spanWalkShift(SamplerKind::Nearest), 0.5);
    EXPECT_EQ(spanWalkShift(SamplerKind::Trilinear), 0.0);
    // After the shift, the voxel owning p is the unit cell holding p: what the leaf DDA sees.
    // (Within rounding only: p + 1/2 may round onto the face; the walk pads spans for that.)
    const double shift = spanWalkShift(SamplerKind::Nearest);
    for (int i = -9; i <= 9; ++i) {
        for (const double p : {i - 0.5, i - 0.5 - kBelowFace, double(i), i + 0.5 - kBelowFace}) {
            EXPECT_EQ(trilinearCell(Vec3d(p) + Vec3d(shift)), nearestVoxel(Vec3d(p))) << "p = " << p;
        }
    }
}

TEST(Convention, NearestSamplerOwnsHalfOpenCubeAroundVoxel)
{
    auto grid = singleVoxel();
    NearestSampler<TreeVoxels> nearest{TreeVoxels(grid->tree())};
    const Vec3d c = kVoxel.asVec3d();
    EXPECT_EQ(nearest(c), kVoxelValue);
    // The closed lower corner and the last doubles before the open upper faces are inside.
    EXPECT_EQ(nearest(c - Vec3d(0.5)), kVoxelValue);
    EXPECT_EQ(nearest(Vec3d(below(c[0] + 0.5), below(c[1] + 0.5), below(c[2] + 0.5))), kVoxelValue);
    for (int axis = 0; axis < 3; ++axis) {
        Vec3d lowOut = c, highOut = c, lowIn = c, highIn = c;
        lowOut[axis] = below(c[axis] - 0.5);
        highOut[axis] = c[axis] + 0.5;
        lowIn[axis] = c[axis] - 0.5;
        highIn[axis] = below(c[axis] + 0.5);
        EXPECT_EQ(nearest(lowOut), 0.0) << "just below the lower face, axis " << axis;
        EXPECT_EQ(nearest(highOut), 0.0) << "on the open upper face, axis " << axis;
        EXPECT_EQ(nearest(lowIn), kVoxelValue) << "on the closed lower face, axis " << axis;
        EXPECT_EQ(nearest(highIn), kVoxelValue) << "just below the upper face, axis " << axis;
    }
}

TEST(Convention, TrilinearSamplerIsTheTentAroundVoxel)
{
    auto grid = singleVoxel();
    TrilinearSampler<TreeVoxels> tri{TreeVoxels(grid->tree())};
    const Vec3d c = kVoxel.asVec3d();
    EXPECT_EQ(tri(c), kVoxelValue);
    // Halfway and quarter-way points are exact in binary: the blend must give them exactly.
    EXPECT_EQ(tri(c + Vec3d(0.5, 0.0, 0.0)), 0.5);
    EXPECT_EQ(tri(c - Vec3d(0.0, 0.5, 0.0)), 0.5);
    EXPECT_EQ(tri(c + Vec3d(0.0, 0.0, -0.25)), 0.75);
    EXPECT_EQ(tri(c + Vec3d(0.5, -0.5, 0.5)), 0.125);
    for (int axis = 0; axis < 3; ++axis) {
        for (const double d : {-1.0, 1.0, -1.5, 2.0}) {
            Vec3d p = c;
            p[axis] += d;
            EXPECT_EQ(tri(p), 0.0) << "distance " << d << " on axis " << axis;
        }
        Vec3d justInside = c, justInsideLow = c;
        justInside[axis] = below(c[axis] + 1.0);
        justInsideLow[axis] = above(c[axis] - 1.0);
        EXPECT_GT(tri(justInside), 0.0) << "just inside the upper reach, axis " << axis;
        EXPECT_GT(tri(justInsideLow), 0.0) << "just inside the lower reach, axis " << axis;
    }
    // A corner of the 26-neighbourhood: inside on all axes at once.
    EXPECT_GT(tri(c - Vec3d(0.95)), 0.0);
    EXPECT_EQ(tri(c - Vec3d(1.0, 0.5, 0.5)), 0.0);
}

TEST(Convention, DenseSamplersMatchTreeSamplersBitForBit)
{
    // Leaves with smooth values, plus a tile, plus a voxel straddling a tile face.
    auto grid = test::sparseIslands(11, 6, 40);
    grid->tree().fill(openvdb::CoordBBox(Coord(48, 0, 0), Coord(55, 7, 7)), 0.7f, true);
    grid->tree().setValueOn(Coord(47, 3, 3), 1.3f);
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    box.expand(2);  // what the renderer's dense copy holds: value voxels plus stencil reach
    const DenseGrid dense(*grid, box);

    TrilinearSampler<TreeVoxels> treeTri{TreeVoxels(grid->tree())};
    TrilinearSampler<DenseVoxels> denseTri{DenseVoxels(dense)};
    NearestSampler<TreeVoxels> treeNear{TreeVoxels(grid->tree())};
    NearestSampler<DenseVoxels> denseNear{DenseVoxels(dense)};

    // Points over the whole box and three voxels past it, where the dense copy answers background.
    std::mt19937 rng(5);
    const Vec3d lo = box.min().asVec3d() - Vec3d(3.0), hi = box.max().asVec3d() + Vec3d(3.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int nonZero = 0;
    constexpr int kPoints = 20000;
    for (int n = 0; n < kPoints; ++n) {
        Vec3d p;
        for (int a = 0; a < 3; ++a) p[a] = lo[a] + (hi[a] - lo[a]) * u(rng);
        // Every eighth point snapped to a half-integer: the nearest and trilinear boundaries.
        if (n % 8 == 0) p = Vec3d(std::round(2.0 * p[0]), std::round(2.0 * p[1]), std::round(2.0 * p[2])) * 0.5;
        const double t = treeTri(p);
        ASSERT_EQ(t, denseTri(p)) << "trilinear at " << p;
        ASSERT_EQ(treeNear(p), denseNear(p)) << "nearest at " << p;
        nonZero += t != 0.0 ? 1 : 0;
    }
    // Not a comparison of zeros: a good share of the points must see density.
    EXPECT_GT(nonZero, kPoints / 100);
}

} // namespace convention_test
} // namespace zeta
