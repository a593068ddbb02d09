/// @file grid_handover_test.cpp
/// @brief The reader child's hand-over: grids of every value type come back equal to what
/// was written (topology, values, tiles of every level, metadata, transform), the real
/// files included; a damaged hand-over is an exception, not a crash.

#include "vdb/grid_handover.h"

#include "support/test_volumes.h"

#include <sys/mman.h>
#include <unistd.h>


#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace zeta {
namespace grid_handover_test {

using openvdb::Coord;
using openvdb::CoordBBox;

/// A memory file, closed at the end of the test.
struct MemoryFile {
    int fd = ::memfd_create("grid_handover_test", MFD_CLOEXEC);
    ~MemoryFile() { ::close(fd); }
};

openvdb::GridPtrVec
roundTrip(const openvdb::GridPtrVec& grids)
{
    MemoryFile file;
    EXPECT_GE(file.fd, 0);
    writeHandOver(grids, file.fd);
    return readHandOver(file.fd);
}

/// Every value (voxels and tiles of every level, with their state), the node counts and
/// the background of two grids of type GridT.
template <typename GridT>
void
expectSameTree(const GridT& a, const GridT& b, const std::string& what)
{
    ASSERT_EQ(a.background(), b.background()) << what;
    ASSERT_EQ(a.tree().nodeCount(), b.tree().nodeCount()) << what;
    ASSERT_TRUE(a.tree().hasSameTopology(b.tree())) << what;
    auto ia = a.tree().cbeginValueAll();
    auto ib = b.tree().cbeginValueAll();
    for (; ia && ib; ++ia, ++ib) {
        ASSERT_EQ(ia.getCoord(), ib.getCoord()) << what;
        ASSERT_EQ(ia.getDepth(), ib.getDepth()) << what << " at " << ia.getCoord();
        ASSERT_EQ(ia.isValueOn(), ib.isValueOn()) << what << " at " << ia.getCoord();
        ASSERT_EQ(*ia, *ib) << what << " at " << ia.getCoord();
    }
    ASSERT_FALSE(ia || ib) << what << ": one tree has more values";
}

/// Name, class, transform, metadata and tree of two grids of any type.
void
expectSameGrid(const openvdb::GridBase& a, const openvdb::GridBase& b, const std::string& what)
{
    ASSERT_EQ(a.type(), b.type()) << what;
    EXPECT_EQ(a.getName(), b.getName()) << what;
    EXPECT_EQ(a.getGridClass(), b.getGridClass()) << what;
    EXPECT_EQ(a.transform(), b.transform()) << what;
    EXPECT_EQ(a.saveFloatAsHalf(), b.saveFloatAsHalf()) << what;
    EXPECT_EQ(a.str(), b.str()) << what << ": metadata";
    EXPECT_EQ(a.activeVoxelCount(), b.activeVoxelCount()) << what;
    EXPECT_EQ(a.memUsage(), b.memUsage()) << what;
    if (a.isType<openvdb::FloatGrid>()) {
        expectSameTree(static_cast<const openvdb::FloatGrid&>(a), static_cast<const openvdb::FloatGrid&>(b), what);
    } else if (a.isType<openvdb::DoubleGrid>()) {
        expectSameTree(static_cast<const openvdb::DoubleGrid&>(a), static_cast<const openvdb::DoubleGrid&>(b), what);
    } else if (a.isType<openvdb::Vec3SGrid>()) {
        expectSameTree(static_cast<const openvdb::Vec3SGrid&>(a), static_cast<const openvdb::Vec3SGrid&>(b), what);
    } else if (a.isType<openvdb::Vec3DGrid>()) {
        expectSameTree(static_cast<const openvdb::Vec3DGrid&>(a), static_cast<const openvdb::Vec3DGrid&>(b), what);
    } else if (a.isType<openvdb::Int32Grid>()) {
        expectSameTree(static_cast<const openvdb::Int32Grid&>(a), static_cast<const openvdb::Int32Grid&>(b), what);
    } else if (a.isType<openvdb::BoolGrid>()) {
        expectSameTree(static_cast<const openvdb::BoolGrid&>(a), static_cast<const openvdb::BoolGrid&>(b), what);
    } else {
        FAIL() << what << ": no comparison for " << a.type();
    }
}

/// A grid of @a GridT holding values at every level: active and inactive voxels (some
/// inactive ones off the background), leaf-, lower- and upper-sized tiles, root tiles far out.
template <typename GridT>
typename GridT::Ptr
everyLevelGrid(const typename GridT::ValueType& background, const typename GridT::ValueType& a,
               const typename GridT::ValueType& b)
{
    auto grid = GridT::create(background);
    grid->setName("every_level");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.25));
    grid->insertMeta("zeta:test", openvdb::StringMetadata("kept"));
    auto acc = grid->getAccessor();
    for (int i = -40; i < 40; i += 3) acc.setValueOn(Coord(i, 2 * i, -i), a);
    acc.setValueOff(Coord(5, 5, 5), b);  // inactive, not background: data too
    grid->tree().addTile(1, Coord(64, 0, 0), b, true);
    grid->tree().addTile(1, Coord(72, 0, 0), a, false);
    grid->tree().addTile(2, Coord(256, 0, 0), a, true);
    grid->tree().addTile(3, Coord(4096, 0, 0), b, true);
    grid->tree().addTile(3, Coord(-8192, 4096, 0), a, false);
    return grid;
}

TEST(GridHandOver, EveryLevelOfAFloatGridComesBack)
{
    test::initOpenVdb();
    const auto grid = everyLevelGrid<openvdb::FloatGrid>(0.0f, 0.5f, 2.0f);
    const auto back = roundTrip({grid});
    ASSERT_EQ(back.size(), 1u);
    expectSameGrid(*grid, *back[0], "float");
}

TEST(GridHandOver, DoubleAndVectorGridsComeBackNodeByNode)
{
    test::initOpenVdb();
    const openvdb::GridPtrVec grids{everyLevelGrid<openvdb::DoubleGrid>(0.25, 1.5, -3.0),
                                    everyLevelGrid<openvdb::Vec3SGrid>(openvdb::Vec3s(0), openvdb::Vec3s(1, 2, 3),
                                                                       openvdb::Vec3s(0.5f)),
                                    everyLevelGrid<openvdb::Vec3DGrid>(openvdb::Vec3d(1), openvdb::Vec3d(-1, 0, 1),
                                                                       openvdb::Vec3d(2))};
    const auto back = roundTrip(grids);
    ASSERT_EQ(back.size(), grids.size());
    for (std::size_t i = 0; i < grids.size(); ++i) expectSameGrid(*grids[i], *back[i], grids[i]->type());
}

TEST(GridHandOver, OtherValueTypesComeBackThroughOpenVdbsStream)
{
    test::initOpenVdb();
    const openvdb::GridPtrVec grids{everyLevelGrid<openvdb::Int32Grid>(0, 7, -2),
                                    everyLevelGrid<openvdb::BoolGrid>(false, true, true)};
    const auto back = roundTrip(grids);
    ASSERT_EQ(back.size(), grids.size());
    for (std::size_t i = 0; i < grids.size(); ++i) expectSameGrid(*grids[i], *back[i], grids[i]->type());
}

TEST(GridHandOver, AFileWithoutGridsGivesNone)
{
    test::initOpenVdb();
    EXPECT_TRUE(roundTrip({}).empty());
}

TEST(GridHandOver, EmptyGridsComeBackEmpty)
{
    test::initOpenVdb();
    const auto grid = openvdb::FloatGrid::create(0.5f);
    const auto back = roundTrip({grid});
    ASSERT_EQ(back.size(), 1u);
    expectSameGrid(*grid, *back[0], "empty float grid");
}

TEST(GridHandOver, ATruncatedHandOverIsRefusedNotCrashed)
{
    test::initOpenVdb();
    const auto grid = everyLevelGrid<openvdb::FloatGrid>(0.0f, 0.5f, 2.0f);
    MemoryFile file;
    writeHandOver({grid}, file.fd);
    const off_t size = ::lseek(file.fd, 0, SEEK_END);
    for (const off_t cut : {off_t(0), off_t(4), off_t(12), size / 3, size / 2, size - 1}) {
        ASSERT_EQ(::ftruncate(file.fd, cut), 0);
        EXPECT_THROW(readHandOver(file.fd), std::runtime_error) << "cut at " << cut << " of " << size;
    }
}

/// Every grid of every real file, read the way the child reads it and handed over.
TEST(GridHandOver, TheRealFilesComeBackEqual)
{
    test::initOpenVdb();
    int files = 0;
    for (const char* name : {"smoke1.vdb", "usd_density_heat.vdb", "sphere_levelset.vdb", "cube_levelset.vdb"}) {
        const openvdb::GridPtrVec grids = test::readVdbIfThere(std::string(ZETA_SHARED_ASSETS) + "/" + name);
        if (grids.empty()) continue;
        const auto back = roundTrip(grids);
        ASSERT_EQ(back.size(), grids.size()) << name;
        for (std::size_t i = 0; i < grids.size(); ++i) expectSameGrid(*grids[i], *back[i], std::string(name) + ":" + grids[i]->getName());
        ++files;
    }
    if (files == 0) GTEST_SKIP() << "no real files in " << ZETA_SHARED_ASSETS;
}

} // namespace grid_handover_test
} // namespace zeta
