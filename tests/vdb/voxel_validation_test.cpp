/// scanValues, whose leaf scan works on lanes and bit masks, against the plain reading of its
/// contract: every stored value visited one by one through OpenVDB's value iterator, on
/// leaves of every kind (partly active, with inactive values off the background, with NaN,
/// infinite, negative and -0 voxels, all background) and with tiles.

#include "support/test_volumes.h"
#include "vdb/voxel_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace zeta {
namespace voxel_validation_test {

/// What scanValues should find, one value at a time.
GridValues
referenceScan(openvdb::FloatGrid& grid)
{
    GridValues values;
    const float background = grid.background();
    values.minValue = values.maxValue = background;
    for (auto it = grid.tree().cbeginValueAll(); it; ++it) {
        const float x = *it;
        if (x < values.minValue) values.minValue = x;
        if (x > values.maxValue) values.maxValue = x;
        if (it.isValueOn() || !(x == background)) {
            // An inactive tile of the background is the background, not a value.
            openvdb::CoordBBox box;
            it.getBoundingBox(box);
            values.valueVoxels.expand(box);
        }
    }
    values.bad = validateVoxels(grid, BadVoxelPolicy::Refuse);
    return values;
}

/// A grid of @a leaves random leaves with every kind of voxel, and some tiles.
openvdb::FloatGrid::Ptr
mixedGrid(unsigned seed, int leaves, bool withBadVoxels)
{
    auto grid = openvdb::FloatGrid::create(0.0f);
    std::mt19937 rng(seed);
    auto acc = grid->getAccessor();
    for (int n = 0; n < leaves; ++n) {
        const openvdb::Coord origin(8 * int(rng() % 64) - 256, 8 * int(rng() % 64) - 256, 8 * int(rng() % 64) - 256);
        const int kind = int(rng() % 4);
        const int voxels = 1 + int(rng() % 40);
        for (int v = 0; v < voxels; ++v) {
            const openvdb::Coord ijk = origin.offsetBy(int(rng() % 8), int(rng() % 8), int(rng() % 8));
            float x = float(rng() % 1000) / 100.0f;
            if (kind == 1) x = -0.0f;
            if (withBadVoxels && rng() % 50 == 0) {
                const float bad[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                      -1.5f};
                x = bad[rng() % 3];
            }
            // Active, or inactive off the background (a value the box must still hold).
            if (kind == 2) {
                acc.setValueOff(ijk, x + 0.5f);
            } else {
                acc.setValueOn(ijk, x);
            }
        }
        if (kind == 3) acc.setValueOn(origin, 0.0f);  // active and equal to the background
    }
    grid->tree().addTile(1, openvdb::Coord(512, 0, 0), 2.5f, true);
    grid->tree().addTile(2, openvdb::Coord(-4096, 0, 0), 0.0f, false);
    return grid;
}

void
expectTheReference(openvdb::FloatGrid& grid)
{
    const GridValues ours = scanValues(grid), theirs = referenceScan(grid);
    EXPECT_EQ(ours.minValue, theirs.minValue);
    EXPECT_EQ(ours.maxValue, theirs.maxValue);
    EXPECT_EQ(ours.valueVoxels, theirs.valueVoxels);
    EXPECT_EQ(ours.bad.nan, theirs.bad.nan);
    EXPECT_EQ(ours.bad.infinite, theirs.bad.infinite);
    EXPECT_EQ(ours.bad.negative, theirs.bad.negative);
    EXPECT_EQ(ours.bad.total() > 0, !ours.bad.examples.empty());
}

TEST(ScanValues, EqualsAValueByValueScanOnEveryKindOfLeaf)
{
    test::initOpenVdb();
    for (unsigned seed = 1; seed <= 6; ++seed) {
        expectTheReference(*mixedGrid(seed, 400, false));
        expectTheReference(*mixedGrid(seed, 400, true));
    }
}

TEST(ScanValues, ALeafWhoseOnlyValueIsInItsLastVoxelGivesThatVoxel)
{
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().setValueOff(openvdb::Coord(7, 7, 7), 3.0f);
    grid->tree().setValueOff(openvdb::Coord(0, 0, 0), 0.0f);  // makes the leaf, holds nothing
    const GridValues values = scanValues(*grid);
    EXPECT_EQ(values.valueVoxels, openvdb::CoordBBox(openvdb::Coord(7), openvdb::Coord(7)));
    EXPECT_EQ(values.maxValue, 3.0f);
}

TEST(ScanValues, ABadVoxelIsCountedAndPlacedInAnyLeafPosition)
{
    test::initOpenVdb();
    for (const openvdb::Coord ijk : {openvdb::Coord(0, 0, 0), openvdb::Coord(7, 0, 3), openvdb::Coord(5, 6, 7)}) {
        auto grid = openvdb::FloatGrid::create(0.0f);
        grid->tree().setValueOn(openvdb::Coord(1, 1, 1), 1.0f);
        grid->tree().setValueOn(ijk, std::numeric_limits<float>::quiet_NaN());
        const GridValues values = scanValues(*grid);
        EXPECT_EQ(values.bad.nan, 1u);
        ASSERT_EQ(values.bad.examples.size(), 1u);
        EXPECT_EQ(values.bad.examples[0], ijk);
    }
}

} // namespace voxel_validation_test
} // namespace zeta
