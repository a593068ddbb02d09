/// @file span_topology_test.cpp
/// @brief The span mask's apron, made as leaf blocks from each leaf's faces, edges and
/// corners, covers exactly the blocks of OpenVDB's one-voxel dilation (voxelMask()): the same
/// spans, bitmap and bounding box, on voxels at every position in a leaf, beside tiles, at
/// negative coordinates, and on the real files.

#include "vdb/span_topology.h"

#include "support/test_volumes.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <tuple>

namespace zeta {
namespace span_topology_test {

using openvdb::Coord;

/// The leaf blocks @a mask holds in a leaf or an active tile (tiles as their blocks).
template <typename TreeT>
std::set<std::tuple<int, int, int>>
coveredBlocks(const TreeT& mask)
{
    std::set<std::tuple<int, int, int>> blocks;
    for (auto leaf = mask.cbeginLeaf(); leaf; ++leaf) {
        const Coord o = leaf->origin();
        blocks.emplace(o.x(), o.y(), o.z());
    }
    auto tile = mask.cbeginValueOn();
    tile.setMaxDepth(tile.getLeafDepth() - 1);
    for (; tile; ++tile) {
        openvdb::CoordBBox box;
        tile.getBoundingBox(box);
        for (int x = box.min().x(); x <= box.max().x(); x += 8) {
            for (int y = box.min().y(); y <= box.max().y(); y += 8) {
                for (int z = box.min().z(); z <= box.max().z(); z += 8) blocks.emplace(x, y, z);
            }
        }
    }
    return blocks;
}

void
expectSameBlocksAsTheVoxelDilation(const openvdb::FloatGrid& grid, const std::string& what)
{
    for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        const SpanTopology topology(grid, sampler);
        const openvdb::BoolTree voxels = topology.voxelMask();
        EXPECT_EQ(coveredBlocks(topology.mask().tree()), coveredBlocks(voxels)) << what;
        openvdb::CoordBBox a, b;
        topology.mask().tree().root().evalActiveBoundingBox(a, false);
        voxels.root().evalActiveBoundingBox(b, false);
        EXPECT_EQ(a, b) << what;
    }
}

TEST(SpanTopology, TheBlockApronReachesFromEveryVoxelOfALeaf)
{
    // One voxel at a time, at each of a leaf's 512 positions: a face, edge or corner voxel
    // reaches 1, 3 or 7 neighbour blocks, an inner one none.
    test::initOpenVdb();
    for (int x = 0; x < 8; ++x) {
        for (int y = 0; y < 8; ++y) {
            for (int z = 0; z < 8; ++z) {
                auto grid = openvdb::FloatGrid::create(0.0f);
                grid->tree().setValue(Coord(-16 + x, 8 + y, 40 + z), 1.0f);
                const SpanTopology topology(*grid, SamplerKind::Trilinear);
                const int faces = (x == 0 || x == 7) + (y == 0 || y == 7) + (z == 0 || z == 7);
                EXPECT_EQ(topology.mask().tree().leafCount(), openvdb::Index64(1) << faces) << x << y << z;
                expectSameBlocksAsTheVoxelDilation(*grid, "voxel " + std::to_string(x) + std::to_string(y) + std::to_string(z));
            }
        }
    }
}

TEST(SpanTopology, TheBlockApronMatchesTheDilationBesideTilesAndIslands)
{
    test::initOpenVdb();
    expectSameBlocksAsTheVoxelDilation(*test::fogSphere(20.0f, openvdb::Vec3f(3.0f, -5.0f, 7.0f)), "fog sphere");
    expectSameBlocksAsTheVoxelDilation(*test::sparseIslands(5), "islands");
    auto grid = test::voxelBox(openvdb::CoordBBox(Coord(-30, -3, 5), Coord(9, 20, 17)), 0.5f);
    grid->tree().addTile(1, Coord(16, 0, 0), 0.5f, true);
    grid->tree().addTile(2, Coord(128, 0, 0), 0.25f, true);
    grid->tree().setValueOff(Coord(-100, 0, 0), 2.0f);  // an inactive value that is not background
    expectSameBlocksAsTheVoxelDilation(*grid, "box beside tiles");
}

TEST(SpanTopology, TheBlockApronMatchesTheDilationOnTheRealFiles)
{
    test::initOpenVdb();
    int files = 0;
    for (const char* name : {"smoke1.vdb", "usd_density_heat.vdb", "sphere_levelset.vdb", "cube_levelset.vdb"}) {
        const openvdb::GridPtrVec grids = test::readVdbIfThere(std::string(ZETA_SHARED_ASSETS) + "/" + name);
        if (grids.empty()) continue;
        for (const auto& base : grids) {
            if (const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) {
                expectSameBlocksAsTheVoxelDilation(*grid, std::string(name) + ":" + grid->getName());
            }
        }
        ++files;
    }
    if (files == 0) GTEST_SKIP() << "no real files in " << ZETA_SHARED_ASSETS;
}

} // namespace span_topology_test
} // namespace zeta
