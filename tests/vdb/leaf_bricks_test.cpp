/// The padded leaf bricks and the lazy voxel cache: every stencil they give is the tree's,
/// wherever the cell lies (inside a leaf, on its +faces, in a tile, across a tile's edge,
/// in the background, far from the origin), and the cache computes each voxel once.

#include "support/test_volumes.h"
#include "support/tree_voxels.h"
#include "vdb/lazy_voxel_cache.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <random>
#include <thread>
#include <vector>

namespace zeta {
namespace leaf_bricks_test {

using openvdb::Coord;
using openvdb::CoordBBox;

/// The tree's own stencil, one getValue per corner: the truth.
void
treeStencil(const openvdb::FloatTree& tree, const Coord& c, float v[8])
{
    TreeVoxels voxels(tree);
    cornerValues(voxels, c, v);
}

/// Every cell of @a box: the bricks' stencil and value equal the tree's, bit for bit.
void
expectStencilsMatch(const openvdb::FloatTree& tree, const LeafBricks& bricks, const CoordBBox& box)
{
    BrickVoxels voxels(bricks);
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> acc(tree);
    int mismatches = 0;
    for (auto it = box.begin(); it; ++it) {
        const Coord c = *it;
        float expected[8], got[8];
        treeStencil(tree, c, expected);
        voxels.stencil(c, got);
        for (int k = 0; k < 8; ++k) {
            if (expected[k] != got[k] && mismatches++ < 5) ADD_FAILURE() << "cell " << c << " corner " << k;
        }
        if (voxels.value(c) != acc.getValue(c) && mismatches++ < 5) ADD_FAILURE() << "value " << c;
    }
    EXPECT_EQ(mismatches, 0);
}

/// A grid with random leaf voxels, a constant tile beside them and background around.
openvdb::FloatGrid::Ptr
leavesBesideTile(const Coord& shift)
{
    auto grid = openvdb::FloatGrid::create(0.0f);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.1f, 2.0f);
    auto acc = grid->getAccessor();
    for (int x = 0; x < 24; ++x) {
        for (int y = 0; y < 16; ++y) {
            for (int z = 0; z < 16; ++z) {
                if (rng() % 3 == 0) acc.setValue(shift.offsetBy(x, y, z), u(rng));
            }
        }
    }
    // A leaf-sized tile of 0.5 and a 128^3 tile of 0.25 next to the leaves.
    grid->tree().addTile(1, shift.offsetBy(24, 0, 0), 0.5f, true);
    grid->tree().addTile(2, shift.offsetBy(128, 0, 0), 0.25f, true);
    return grid;
}

/// Each stencil test runs twice: with bricks (the cap of the renderer) and without any (a
/// cap of 0 bytes: the stencils read the leaves and their neighbours).
class LeafBricksModes : public ::testing::TestWithParam<std::size_t> {
protected:
    void SetUp() override
    {
        test::initOpenVdb();
    }
};

INSTANTIATE_TEST_SUITE_P(Copied, LeafBricksModes, ::testing::Values(LeafBricks::kMaxBrickBytes));
INSTANTIATE_TEST_SUITE_P(FromTheLeaves, LeafBricksModes, ::testing::Values(std::size_t(0)));

TEST_P(LeafBricksModes, StencilsEqualTheTreeInLeavesOnTheirFacesAndBeyond)
{
    test::initOpenVdb();
    const auto grid = leavesBesideTile(Coord(0));
    const LeafBricks bricks(grid->tree(), nullptr, GetParam());
    EXPECT_EQ(bricks.brickCount(), bricks.copies() ? grid->tree().leafCount() : 0u);
    // Every cell from one voxel before the leaves to past the leaf-sized tile.
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(-2), Coord(34, 17, 17)));
}

TEST_P(LeafBricksModes, StencilsEqualTheTreeAcrossLargeTileEdges)
{
    test::initOpenVdb();
    const auto grid = leavesBesideTile(Coord(0));
    const LeafBricks bricks(grid->tree(), nullptr, GetParam());
    // Inside the tile a block is uniform; on its +x face, beside background of another value, not.
    EXPECT_LE(bricks.index().getValue(Coord(160, 40, 40)), LeafBricks::kFirstUniform);
    EXPECT_EQ(bricks.index().getValue(Coord(248, 40, 40)), LeafBricks::kNoBrick);
    // The 128^3 tile's -x face, its interior and its +x face into the background.
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(124, -1, -1), Coord(132, 9, 9)));
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(250, 120, 120), Coord(258, 129, 129)));
}

TEST_P(LeafBricksModes, FacesBetweenAdjacentTilesAreUniformOnlyForTheSameValue)
{
    // Three 128^3 tiles in a row along x: 0.25 | 0.25 | 0.75. Across the first face the
    // neighbour is the same value (its blocks stay uniform but for the face's +edges, which
    // reach background); across the second, another value (every face block reads the tree).
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().addTile(2, Coord(0), 0.25f, true);
    grid->tree().addTile(2, Coord(128, 0, 0), 0.25f, true);
    grid->tree().addTile(2, Coord(256, 0, 0), 0.75f, true);
    const LeafBricks bricks(grid->tree(), nullptr, GetParam());
    EXPECT_LE(bricks.index().getValue(Coord(120, 40, 40)), LeafBricks::kFirstUniform);
    EXPECT_EQ(bricks.index().getValue(Coord(120, 120, 40)), LeafBricks::kNoBrick);
    EXPECT_EQ(bricks.index().getValue(Coord(248, 40, 40)), LeafBricks::kNoBrick);
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(118, 110, 110), Coord(130, 129, 129)));
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(118, 30, 30), Coord(130, 40, 40)));
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(246, 30, 30), Coord(258, 40, 40)));
}

TEST_P(LeafBricksModes, StencilsEqualTheTreeAtNegativeAndFarCoordinates)
{
    test::initOpenVdb();
    for (const Coord shift : {Coord(-40, -17, -1000), Coord(1000000, -2000000, 3000000)}) {
        const auto grid = leavesBesideTile(shift);
        const LeafBricks bricks(grid->tree(), nullptr, GetParam());
        expectStencilsMatch(grid->tree(), bricks, CoordBBox(shift.offsetBy(-2), shift.offsetBy(26, 17, 17)));
    }
}

TEST_P(LeafBricksModes, ExtraBlocksGetBricksThatReadTheTree)
{
    test::initOpenVdb();
    const auto grid = leavesBesideTile(Coord(0));
    // The trilinear span mask: the leaves' apron adds leaves that hold no density leaf.
    const SpanTopology topology(*grid, SamplerKind::Trilinear);
    const LeafBricks bricks(grid->tree(), &topology.mask().tree(), GetParam());
    if (bricks.copies()) EXPECT_GT(bricks.brickCount(), grid->tree().leafCount());
    expectStencilsMatch(grid->tree(), bricks, CoordBBox(Coord(-10), Coord(34, 25, 25)));
}

TEST_P(LeafBricksModes, TrilinearSamplesEqualTheTreeSampler)
{
    test::initOpenVdb();
    const auto grid = test::fogSphere(20.0f, openvdb::Vec3f(3.0f, -5.0f, 7.0f));
    const LeafBricks bricks(grid->tree(), nullptr, GetParam());
    TrilinearSampler<TreeVoxels> tree{TreeVoxels(grid->tree())};
    TrilinearSampler<BrickVoxels> brick{BrickVoxels(bricks)};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-30.0, 30.0);
    for (int n = 0; n < 20000; ++n) {
        const openvdb::Vec3d p(u(rng), u(rng), u(rng));
        ASSERT_EQ(tree(p), brick(p)) << p;
    }
}

TEST(LeafBricks, TheCapDecidesWhetherBricksAreMade)
{
    test::initOpenVdb();
    const auto grid = leavesBesideTile(Coord(0));
    const std::size_t all = grid->tree().leafCount() * LeafBricks::kBrickVoxels * sizeof(float);
    EXPECT_TRUE(LeafBricks(grid->tree(), nullptr, all).copies());
    const LeafBricks none(grid->tree(), nullptr, all - 1);
    EXPECT_FALSE(none.copies());
    EXPECT_EQ(none.brickCount(), 0u);
    // Without bricks a sampler copies nothing.
    BrickVoxels voxels(none);
    float v[8];
    voxels.stencil(Coord(7, 7, 7), v);
    EXPECT_EQ(none.filledCount(), 0u);
}

TEST(LeafBricks, TheTableMarksEmptyBlocksUniformTilesAndBricksStillToFill)
{
    test::initOpenVdb();
    // A 128^3 tile at the origin, a leaf on its +x face and one at its far corner.
    openvdb::FloatGrid grid(0.0f);
    grid.tree().addTile(2, Coord(0), 0.4f, true);
    grid.tree().setValueOn(Coord(130, 3, 3), 0.7f);
    grid.tree().setValueOn(Coord(-5, 200, 200), 0.2f);
    const LeafBricks bricks(grid.tree());
    const BrickTable table = bricks.table();
    ASSERT_NE(table.entries, nullptr);
    auto entry = [&](const Coord& ijk) {
        const int bx = (ijk.x() >> 3) - table.origin[0], by = (ijk.y() >> 3) - table.origin[1],
                  bz = (ijk.z() >> 3) - table.origin[2];
        return table.entries[(std::size_t(bx) * table.dim[1] + by) * table.dim[2] + bz];
    };
    EXPECT_EQ(entry(Coord(60, 150, 60)), kEmptyBlock) << "no leaf, no tile";
    EXPECT_EQ(entry(Coord(130, 3, 3)), -1) << "a leaf's brick, not filled yet";
    EXPECT_EQ(entry(Coord(120, 3, 3)), -1) << "a tile block whose stencils reach the leaf";
    // A uniform tile block: a brick of the tile's value, past the leaves' bricks.
    const std::int32_t uniform = entry(Coord(60, 60, 60));
    ASSERT_GE(uniform, std::int32_t(bricks.brickCount()));
    for (int v = 0; v < LeafBricks::kBrickVoxels; v += 37) {
        EXPECT_EQ(table.bricks[std::size_t(uniform) * LeafBricks::kBrickVoxels + std::size_t(v)], 0.4f);
    }
    // A sampler filling the leaf's brick publishes it.
    BrickVoxels voxels(bricks);
    float v[8];
    voxels.stencil(Coord(130, 3, 3), v);
    EXPECT_GE(entry(Coord(130, 3, 3)), 0);
    EXPECT_LT(entry(Coord(130, 3, 3)), std::int32_t(bricks.brickCount()));
}

TEST(LeafBricks, ABrickIsFilledOnlyWhenASamplerFirstReachesItsBlock)
{
    test::initOpenVdb();
    const auto grid = leavesBesideTile(Coord(0));
    const LeafBricks bricks(grid->tree());
    EXPECT_EQ(bricks.filledCount(), 0u);
    const std::size_t empty = bricks.memoryBytes();
    BrickVoxels voxels(bricks);
    float v[8];
    voxels.stencil(Coord(1, 2, 3), v);
    voxels.stencil(Coord(4, 5, 6), v);  // the same block: no second brick
    EXPECT_EQ(bricks.filledCount(), 1u);
    BrickVoxels other(bricks);
    other.stencil(Coord(2, 2, 2), v);  // another thread's view finds it filled
    other.stencil(Coord(9, 2, 2), v);
    EXPECT_EQ(bricks.filledCount(), 2u);
    EXPECT_EQ(bricks.memoryBytes(), empty + 2 * LeafBricks::kBrickVoxels * sizeof(float));
}

TEST_P(LeafBricksModes, ThreadsFillingBricksAtOnceReadWhatTheTreeHolds)
{
    test::initOpenVdb();
    const auto grid = test::fogSphere(20.0f, openvdb::Vec3f(3.0f, -5.0f, 7.0f));
    const LeafBricks bricks(grid->tree(), nullptr, GetParam());
    std::vector<std::thread> threads;
    std::atomic<int> mismatches{0};
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            TrilinearSampler<TreeVoxels> tree{TreeVoxels(grid->tree())};
            TrilinearSampler<BrickVoxels> brick{BrickVoxels(bricks)};
            std::mt19937_64 rng(11);  // every thread the same points, so they race for the same bricks
            std::uniform_real_distribution<double> u(-30.0, 30.0);
            for (int n = 0; n < 5000 + t; ++n) {
                const openvdb::Vec3d p(u(rng), u(rng), u(rng));
                if (tree(p) != brick(p)) ++mismatches;
            }
        });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(mismatches.load(), 0);
    EXPECT_LE(bricks.filledCount(), bricks.brickCount());
    EXPECT_EQ(bricks.filledCount() > 0, bricks.copies());
}

TEST(LazyVoxelCache, ComputesEachVoxelOnceAndKeepsIt)
{
    test::initOpenVdb();
    openvdb::BoolTree topology(false);
    topology.fill(CoordBBox(Coord(0), Coord(15, 7, 7)), true, true);
    topology.voxelizeActiveTiles();
    LazyVoxelCache cache(topology);
    EXPECT_EQ(cache.blockCount(), 2u);
    LazyVoxelCache::Reader reader(cache);
    std::uint64_t computed = 0, work = 0;
    int calls = 0;
    auto f = [&](const Coord& c) {
        ++calls;
        return float(c.x() + 100 * c.y() + 10000 * c.z());
    };
    for (int pass = 0; pass < 3; ++pass) {
        for (auto it = CoordBBox(Coord(0), Coord(15, 7, 7)).begin(); it; ++it) {
            ASSERT_EQ(reader.get(*it, f, computed, work), f(*it));
        }
    }
    // Three passes of checks call f directly 3 * 1024 times; the cache called it 1024 times.
    EXPECT_EQ(computed, 1024u);
    EXPECT_EQ(calls, 1024 + 3 * 1024);
    // Outside the topology nothing is kept: every get computes.
    computed = 0;
    reader.get(Coord(100), f, computed, work);
    reader.get(Coord(100), f, computed, work);
    EXPECT_EQ(computed, 2u);
}

TEST(LazyVoxelCache, ThreadsFillingTogetherSeeTheSameValues)
{
    test::initOpenVdb();
    openvdb::BoolTree topology(false);
    const CoordBBox box(Coord(-16), Coord(15));
    topology.fill(box, true, true);
    topology.voxelizeActiveTiles();
    LazyVoxelCache cache(topology);
    std::atomic<std::uint64_t> total{0}, totalWork{0};
    tbb::parallel_for(0, 64, [&](int) {
        LazyVoxelCache::Reader reader(cache);
        std::uint64_t computed = 0, work = 0;
        // Each computation is 3 units of work, counted where the reader stored its value.
        auto f = [&work](const Coord& c) {
            work += 3;
            return float(c.x() * 3 - c.y() * 5 + c.z() * 7);
        };
        for (auto it = box.begin(); it; ++it) {
            if (reader.get(*it, f, computed, work) != f(*it)) ADD_FAILURE() << *it;
            work -= 3;  // the check's own call of f
        }
        total += computed;
        totalWork += work;
    });
    // Races may compute a voxel more than once, never less, and never store another value.
    EXPECT_GE(total.load(), box.volume());
    // Counts follow the stored values, not the schedule: each voxel once.
    EXPECT_EQ(total.load(), box.volume());
    EXPECT_EQ(totalWork.load(), 3 * box.volume());
}

} // namespace leaf_bricks_test
} // namespace zeta
