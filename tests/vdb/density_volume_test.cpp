/// DensityVolume and GridCatalog: what a grid becomes on its way in (float, validated, value
/// box and range), what is refused with which message, and how --grid selectors resolve.

#include "support/test_volumes.h"
#include "vdb/grid_catalog.h"
#include "zeta/error.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

namespace zeta {
namespace density_volume_test {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::Vec3d;

/// The unit roundoff of IEEE half (11-bit significand): the relative error of storing a
/// float as half, and so (to first order) of an image rendered from half-stored voxels.
constexpr double kHalfUnitRoundoff = 1.0 / 2048.0;

/// The usd_density_heat.vdb transform: voxels 0.703 x 0.703 x 0.716 and an offset.
openvdb::math::Transform::Ptr
usdLikeTransform()
{
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(Vec3d(0.703, 0.703, 0.716));
    m.postTranslate(Vec3d(-8.44, -8.44, -24.1));
    return openvdb::math::Transform::createLinearTransform(m);
}

/// The InputError message fromGrid gives, or "" if it accepts the grid.
std::string
refusal(openvdb::GridBase::Ptr grid, bool levelSetToFog = false)
{
    try {
        DensityVolume::fromGrid(grid, "mem", BadVoxelPolicy::Refuse, levelSetToFog);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

bool
contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

openvdb::FloatGrid::Ptr
emptyDensity(float background = 0.0f)
{
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(background);
    grid->setName("density");
    return grid;
}

TEST(DensityVolume, DoubleGridConvertedToFloat)
{
    test::initOpenVdb();
    auto d = openvdb::DoubleGrid::create(0.0);
    d->setName("smoke");
    d->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    d->setGridClass(openvdb::GRID_FOG_VOLUME);
    d->insertMeta("author", openvdb::StringMetadata("test"));
    const double third = 1.0 / 3.0;
    d->tree().setValueOn(Coord(1, 2, 3), 0.1);
    d->tree().setValueOn(Coord(-4, 5, 6), third);
    d->tree().setValueOff(Coord(9, 9, 9), 0.7);
    d->tree().fill(CoordBBox(Coord(16), Coord(23)), 0.25, /*active=*/true);

    const DensityVolume v = DensityVolume::fromGrid(d, "mem", BadVoxelPolicy::Refuse);
    const openvdb::FloatTree& t = v.grid().tree();
    EXPECT_EQ(t.getValue(Coord(1, 2, 3)), float(0.1));
    EXPECT_EQ(t.getValue(Coord(-4, 5, 6)), float(third));
    EXPECT_EQ(t.getValue(Coord(9, 9, 9)), 0.7f);
    EXPECT_FALSE(t.isValueOn(Coord(9, 9, 9))) << "activity is kept";
    EXPECT_EQ(t.getValue(Coord(20, 17, 23)), 0.25f);
    EXPECT_EQ(t.activeVoxelCount(), d->tree().activeVoxelCount());
    EXPECT_EQ(v.gridName(), "smoke");
    EXPECT_EQ(v.grid().voxelSize(), Vec3d(0.5));
    EXPECT_EQ(v.grid().getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(v.grid().metaValue<std::string>("author"), "test");
    EXPECT_EQ(v.maxValue(), 0.7f);
}

TEST(DensityVolume, DoubleBeyondFloatRangeIsRefusedAsInfinite)
{
    test::initOpenVdb();
    auto d = openvdb::DoubleGrid::create(0.0);
    d->tree().setValueOn(Coord(2, 3, 4), 1e300);
    const std::string m = refusal(d);
    EXPECT_TRUE(contains(m, "1 infinite")) << m;
    EXPECT_TRUE(contains(m, "[2,3,4]")) << m;
}

TEST(DensityVolume, HalfStoredGridRendersLikeFloatToHalfPrecision)
{
    auto grid = test::sparseIslands(5, 8, 40);
    const std::string path = test::scratchFolder() + "/half.vdb";
    auto halfGrid = grid->deepCopy();
    halfGrid->setSaveFloatAsHalf(true);
    test::writeVdb(path, {halfGrid});
    const DensityVolume loaded = DensityVolume::load(path, "", BadVoxelPolicy::Refuse);
    ASSERT_TRUE(loaded.grid().saveFloatAsHalf());

    // Every voxel comes back as the nearest half; some of them must differ from the float.
    int rounded = 0;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
        const float h = float(openvdb::math::half(*it));
        ASSERT_EQ(loaded.grid().tree().getValue(it.getCoord()), h) << "at " << it.getCoord();
        rounded += h != *it ? 1 : 0;
    }
    ASSERT_GT(rounded, 0) << "the test grid must hold values a half cannot";
    EXPECT_EQ(loaded.valueVoxels(), test::volumeOf(grid).valueVoxels());

    test::EaSettings s = test::smallSettings(48, 36);
    s.camera.eye = Vec3d(90.0, 70.0, 120.0);
    s.extinction = 0.5;
    s.zeta = ZetaMode::Exact;    // a table would be scaled by the slightly different max value
    s.minTransmittance = 0.0;    // a threshold could stop the two rays a step apart
    for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        s.sampler = sampler;
        const RenderResult a = render(test::volumeOf(grid), s);
        const RenderResult b = render(loaded, s);
        const auto d = compareImages(a.image, b.image);
        EXPECT_LE(d.maxAbs, kHalfUnitRoundoff) << d.describe();
        EXPECT_GT(d.maxAbs, 0.0) << "half storage must show at all";
        EXPECT_GT(channelMean(a.image, 3), 1e-3) << "the volume must be visible";
    }
}

TEST(DensityVolume, ValueVoxelsCoverActiveVoxelsTilesAndNonBackgroundInactive)
{
    auto grid = emptyDensity();
    auto& tree = grid->tree();
    tree.setValueOn(Coord(1, 2, 3), 0.5f);
    tree.fill(CoordBBox(Coord(64), Coord(71)), 0.3f, /*active=*/true);
    tree.setValueOff(Coord(-20, 5, 5), 0.25f);
    tree.fill(CoordBBox(Coord(0, 200, 0), Coord(7, 207, 7)), 0.1f, /*active=*/false);
    // Inactive and equal to the background: stored, but carries nothing.
    tree.setValueOff(Coord(100, 100, 100), 0.0f);
    tree.setValueOff(Coord(-300, 0, 0), 0.0f);

    const DensityVolume v = test::volumeOf(grid);
    EXPECT_EQ(v.valueVoxels(), CoordBBox(Coord(-20, 2, 0), Coord(71, 207, 71)));
}

TEST(DensityVolume, ActiveVoxelsEqualToBackgroundStillCount)
{
    auto grid = emptyDensity();
    grid->tree().setValueOn(Coord(4, 4, 4), 0.0f);
    grid->tree().setValueOn(Coord(9, 1, 2), 0.5f);
    EXPECT_EQ(test::volumeOf(grid).valueVoxels(), CoordBBox(Coord(4, 1, 2), Coord(9, 4, 4)));
}

TEST(DensityVolume, EmptyGridHasNoValueVoxels)
{
    auto grid = emptyDensity();
    grid->tree().setValueOff(Coord(3, 3, 3), 0.0f);
    const DensityVolume v = test::volumeOf(grid);
    EXPECT_TRUE(v.valueVoxels().empty());
    EXPECT_TRUE(v.worldBounds().min()[0] > v.worldBounds().max()[0]) << "no world box";
    EXPECT_EQ(v.minValue(), 0.0f);
    EXPECT_EQ(v.maxValue(), 0.0f);
}

TEST(DensityVolume, MinMaxIncludeBackground)
{
    auto grid = emptyDensity();
    grid->tree().setValueOn(Coord(1, 1, 1), 0.25f);
    grid->tree().setValueOn(Coord(2, 1, 1), 3.0f);
    grid->tree().fill(CoordBBox(Coord(8), Coord(15)), 1.5f, true);
    DensityVolume v = test::volumeOf(grid);
    EXPECT_EQ(v.minValue(), 0.0f) << "the background is a value the ray sees";
    EXPECT_EQ(v.maxValue(), 3.0f);

    auto fog = emptyDensity(0.125f);
    fog->tree().setValueOn(Coord(1, 1, 1), 0.5f);
    fog->tree().fill(CoordBBox(Coord(8), Coord(15)), 4.0f, true);
    v = test::volumeOf(fog);
    EXPECT_EQ(v.minValue(), 0.125f);
    EXPECT_EQ(v.maxValue(), 4.0f) << "tiles count";
}

TEST(DensityVolume, MinVoxelSizeAndWorldBoundsForNonUniformVoxels)
{
    auto grid = test::voxelBox(CoordBBox(Coord(1, 1, 31), Coord(23, 23, 72)), 0.5f);
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(Vec3d(0.703, 0.5, 0.716));
    m.postTranslate(Vec3d(-8.44, 3.0, -24.1));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
    ASSERT_FALSE(grid->hasUniformVoxels());
    const DensityVolume v = test::volumeOf(grid);
    EXPECT_DOUBLE_EQ(v.minVoxelSize(), 0.5);
    // The world box spans the voxel centres of the value box.
    const openvdb::BBoxd w = v.worldBounds();
    const Vec3d lo = grid->indexToWorld(Vec3d(1, 1, 31)), hi = grid->indexToWorld(Vec3d(23, 23, 72));
    /// The same affine map applied to the same points: a few roundings of coordinates ~ 50.
    constexpr double kWorldTolerance = 1e-12;
    EXPECT_NEAR((w.min() - lo).length(), 0.0, kWorldTolerance);
    EXPECT_NEAR((w.max() - hi).length(), 0.0, kWorldTolerance);
}

TEST(DensityVolume, FrustumTransformIsRefused)
{
    auto grid = test::voxelBox(CoordBBox(Coord(0), Coord(3)), 0.5f);
    grid->setTransform(openvdb::math::Transform::createFrustumTransform(
        openvdb::BBoxd(Vec3d(0.0), Vec3d(10.0)), /*taper=*/0.5, /*depth=*/10.0));
    ASSERT_FALSE(grid->transform().isLinear());
    const std::string m = refusal(grid);
    EXPECT_TRUE(contains(m, "frustum")) << "'" << m << "'";
    EXPECT_TRUE(contains(m, "mem")) << "the message names the grid: " << m;
}

TEST(DensityVolume, BadVoxelsAreRefusedWithCountAndPlace)
{
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    auto grid = emptyDensity();
    grid->tree().setValueOn(Coord(1, 2, 3), 0.5f);
    grid->tree().setValueOn(Coord(4, 5, 6), nan);
    const std::string one = refusal(grid);
    EXPECT_TRUE(contains(one, "1 NaN voxel")) << one;
    EXPECT_TRUE(contains(one, "[4,5,6]")) << one;
    EXPECT_TRUE(contains(one, "mem")) << one;

    grid->tree().setValueOff(Coord(-7, 0, 2), nan);  // inactive values are read by trilinear too
    grid->tree().setValueOn(Coord(30, 1, 1), inf);
    grid->tree().setValueOn(Coord(40, 1, 1), -inf);
    grid->tree().setValueOn(Coord(50, 1, 1), -0.25f);
    const std::string many = refusal(grid);
    EXPECT_TRUE(contains(many, "2 NaN")) << many;
    EXPECT_TRUE(contains(many, "2 infinite")) << "-inf counts as infinite: " << many;
    EXPECT_TRUE(contains(many, "1 negative")) << many;
    EXPECT_TRUE(contains(many, "voxels")) << many;
}

TEST(DensityVolume, NegativeTileIsCountedByVolume)
{
    auto grid = emptyDensity();
    grid->tree().fill(CoordBBox(Coord(16), Coord(23)), -1.0f, /*active=*/true);
    const std::string m = refusal(grid);
    EXPECT_TRUE(contains(m, "512 negative")) << m;
}

TEST(DensityVolume, BadBackgroundIsRefused)
{
    auto grid = emptyDensity(std::numeric_limits<float>::quiet_NaN());
    grid->tree().setValueOn(Coord(1, 1, 1), 0.5f);
    EXPECT_TRUE(contains(refusal(grid), "background")) << refusal(grid);
}

TEST(DensityVolume, NegativeZeroIsNotNegative)
{
    auto grid = emptyDensity();
    grid->tree().setValueOn(Coord(1, 1, 1), -0.0f);
    EXPECT_EQ(refusal(grid), "");
}

TEST(DensityVolume, SanitizeZeroesAndCountsBadVoxels)
{
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    auto grid = emptyDensity();
    grid->tree().setValueOn(Coord(1, 2, 3), 0.5f);
    grid->tree().setValueOn(Coord(4, 5, 6), nan);
    grid->tree().setValueOff(Coord(-7, 0, 2), nan);
    grid->tree().setValueOn(Coord(30, 1, 1), inf);
    grid->tree().setValueOn(Coord(40, 1, 1), -2.0f);
    grid->tree().fill(CoordBBox(Coord(64), Coord(71)), -1.0f, true);

    const DensityVolume v = DensityVolume::fromGrid(grid, "mem", BadVoxelPolicy::Sanitize);
    const BadVoxelReport& r = v.badVoxels();
    EXPECT_EQ(r.nan, 2u);
    EXPECT_EQ(r.infinite, 1u);
    EXPECT_EQ(r.negative, 1u + 512u) << "a voxel and an 8^3 tile";
    EXPECT_FALSE(r.badBackground);
    const openvdb::FloatTree& t = v.grid().tree();
    for (const Coord& c : {Coord(4, 5, 6), Coord(-7, 0, 2), Coord(30, 1, 1), Coord(40, 1, 1), Coord(66, 67, 68)}) {
        EXPECT_EQ(t.getValue(c), 0.0f) << "at " << c;
    }
    EXPECT_EQ(t.getValue(Coord(1, 2, 3)), 0.5f) << "good voxels stay";
    EXPECT_EQ(v.minValue(), 0.0f);
    EXPECT_EQ(v.maxValue(), 0.5f);
}

TEST(DensityVolume, SanitizeZeroesBadBackground)
{
    auto grid = emptyDensity(std::numeric_limits<float>::quiet_NaN());
    grid->tree().setValueOn(Coord(1, 1, 1), 0.5f);
    const DensityVolume v = DensityVolume::fromGrid(grid, "mem", BadVoxelPolicy::Sanitize);
    EXPECT_TRUE(v.badVoxels().badBackground);
    // The leaf's other voxels hold the background too: they are bad voxels of their own.
    EXPECT_GE(v.badVoxels().nan, 511u);
    EXPECT_EQ(v.grid().background(), 0.0f);
    EXPECT_EQ(v.grid().tree().getValue(Coord(2, 1, 1)), 0.0f);
    EXPECT_EQ(v.grid().tree().getValue(Coord(1000, 0, 0)), 0.0f);
    EXPECT_EQ(v.minValue(), 0.0f);
    EXPECT_EQ(v.maxValue(), 0.5f);
}

TEST(DensityVolume, LevelSetRefusedUnlessConvertedToFog)
{
    test::initOpenVdb();
    auto sdf = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(8.0f, openvdb::Vec3f(0.0f), 1.0f, 3.0f);
    ASSERT_EQ(sdf->getGridClass(), openvdb::GRID_LEVEL_SET);
    const std::string m = refusal(sdf);
    EXPECT_TRUE(contains(m, "level set")) << m;
    EXPECT_TRUE(contains(m, "--from-level-set")) << m;

    const DensityVolume fog = DensityVolume::fromGrid(sdf, "mem", BadVoxelPolicy::Refuse, /*levelSetToFog=*/true);
    EXPECT_EQ(fog.grid().getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(fog.minValue(), 0.0f);
    EXPECT_EQ(fog.maxValue(), 1.0f);
    EXPECT_EQ(fog.grid().tree().getValue(Coord(0)), 1.0f) << "inside is 1";
    // The caller's level set is left as it was.
    EXPECT_EQ(sdf->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_LT(sdf->tree().getValue(Coord(0)), 0.0f);
}

TEST(DensityVolume, UsdLikeNonUniformTransformRenders)
{
    auto grid = test::sparseIslands(2, 10, 40);
    grid->setTransform(usdLikeTransform());
    ASSERT_FALSE(grid->hasUniformVoxels());
    const DensityVolume v = test::volumeOf(grid);
    test::EaSettings s = test::smallSettings(48, 36);
    s.extinction = 2.0;
    for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        s.sampler = sampler;
        const RenderResult r = render(v, s);
        EXPECT_GT(r.stats.raysHit, 0u);
        EXPECT_GT(channelMean(r.image, 3), 1e-3) << "the volume must be visible";
    }
}

TEST(DensityVolume, RealUsdDensityHeatFileRenders)
{
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/usd_density_heat.vdb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    const GridCatalog catalog(path);
    ASSERT_EQ(catalog.entries().size(), 2u);
    EXPECT_EQ(catalog.select("").selector, "density");

    const DensityVolume v = DensityVolume::load(path, "", BadVoxelPolicy::Refuse);
    EXPECT_EQ(v.label(), path + ":density");
    EXPECT_FALSE(v.grid().hasUniformVoxels());
    /// The file's listing gives the voxel size to three places.
    constexpr double kListedPrecision = 5e-4;
    EXPECT_NEAR(v.minVoxelSize(), 0.703, kListedPrecision);
    EXPECT_TRUE(v.valueVoxels().isInside(CoordBBox(Coord(1, 1, 31), Coord(23, 23, 72))))
        << "the active box the file's listing gives: " << v.valueVoxels();
    test::EaSettings s = test::smallSettings(48, 36);
    s.extinction = 2.0 / v.minVoxelSize();
    const RenderResult r = render(v, s);
    EXPECT_GT(channelMean(r.image, 3), 1e-3) << "the volume must be visible";

    const DensityVolume heat = DensityVolume::load(path, "heat", BadVoxelPolicy::Refuse);
    EXPECT_EQ(heat.gridName(), "heat");
}

/// A file of: velocity (vec3s), density (0.5), heat (0.2), density again (0.9).
std::string
writeCatalogFile(const std::string& folder)
{
    auto velocity = openvdb::Vec3SGrid::create();
    velocity->setName("velocity");
    velocity->tree().setValueOn(Coord(0), openvdb::Vec3s(1.0f));
    auto first = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.5f);
    auto heat = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.2f);
    heat->setName("heat");
    auto second = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.9f);
    const std::string path = folder + "/grids.vdb";
    test::writeVdb(path, {velocity, first, heat, second});
    return path;
}

/// The InputError message of select(), or "" if it selects.
std::string
selectRefusal(const GridCatalog& catalog, const std::string& selector)
{
    try {
        catalog.select(selector);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(GridCatalog, DuplicateNamesGetIndexedSelectors)
{
    const GridCatalog catalog(writeCatalogFile(test::scratchFolder()));
    ASSERT_EQ(catalog.entries().size(), 4u);
    const char* selectors[] = {"velocity", "density", "heat", "density[1]"};
    for (int k = 0; k < 4; ++k) EXPECT_EQ(catalog.entries()[k].selector, selectors[k]);
    EXPECT_EQ(catalog.entries()[3].name, "density");
    EXPECT_EQ(catalog.entries()[3].duplicate, 1);
    EXPECT_EQ(catalog.entries()[0].type, "vec3s");
    EXPECT_FALSE(catalog.entries()[0].scalar);

    // Each selector reads its own grid.
    const auto valueOf = [&](const std::string& selector) {
        auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(catalog.read(catalog.select(selector)));
        return grid ? grid->tree().getValue(Coord(0)) : -1.0f;
    };
    EXPECT_EQ(valueOf("density"), 0.5f);
    EXPECT_EQ(valueOf("density[0]"), 0.5f);
    EXPECT_EQ(valueOf("density[1]"), 0.9f);
    EXPECT_EQ(valueOf("heat"), 0.2f);
}

TEST(GridCatalog, EmptySelectorPrefersDensityElseFirstScalar)
{
    const std::string folder = test::scratchFolder();
    const GridCatalog withDensity(writeCatalogFile(folder));
    EXPECT_EQ(withDensity.select("").selector, "density");

    auto velocity = openvdb::Vec3SGrid::create();
    velocity->setName("velocity");
    auto temperature = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.2f);
    temperature->setName("temperature");
    auto heat = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.3f);
    heat->setName("heat");
    // A vector grid named density is not the density.
    auto vectorDensity = openvdb::Vec3SGrid::create();
    vectorDensity->setName("density");
    const std::string path = folder + "/no_density.vdb";
    test::writeVdb(path, {velocity, vectorDensity, temperature, heat});
    EXPECT_EQ(GridCatalog(path).select("").selector, "temperature");

    const std::string vectorsOnly = folder + "/vectors.vdb";
    test::writeVdb(vectorsOnly, {velocity});
    const std::string m = selectRefusal(GridCatalog(vectorsOnly), "");
    EXPECT_TRUE(contains(m, "no scalar")) << m;
    EXPECT_TRUE(contains(m, "'velocity' (vec3s)")) << m;
}

TEST(GridCatalog, UnknownNameListsTheGrids)
{
    const std::string path = writeCatalogFile(test::scratchFolder());
    const GridCatalog catalog(path);
    for (const std::string selector : {"smoke", "density[2]", "heat[1]", "Density"}) {
        const std::string m = selectRefusal(catalog, selector);
        EXPECT_TRUE(contains(m, path)) << m;
        EXPECT_TRUE(contains(m, "'" + selector + "'")) << m;
        for (const std::string listed : {"'velocity' (vec3s)", "'density' (float)", "'heat' (float)",
                                         "'density[1]' (float)"}) {
            EXPECT_TRUE(contains(m, listed)) << selector << ": " << m;
        }
    }
}

TEST(GridCatalog, VectorGridIsRefusedNamingItsType)
{
    const GridCatalog catalog(writeCatalogFile(test::scratchFolder()));
    const std::string m = selectRefusal(catalog, "velocity");
    EXPECT_TRUE(contains(m, "vec3s")) << m;
    EXPECT_TRUE(contains(m, "'velocity'")) << m;
}

TEST(GridCatalog, MissingAndNonVdbFilesAreRefused)
{
    const std::string folder = test::scratchFolder();
    EXPECT_THROW(GridCatalog(folder + "/absent.vdb"), InputError);
    EXPECT_THROW(GridCatalog{folder}, InputError);
    const std::string text = folder + "/text.vdb";
    {
        std::FILE* f = std::fopen(text.c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fputs("not a vdb file\n", f);
        std::fclose(f);
    }
    EXPECT_THROW(GridCatalog{text}, InputError);
}

TEST(GridCatalog, LoadBySelectorLabelsVolumeWithFileAndSelector)
{
    const std::string path = writeCatalogFile(test::scratchFolder());
    const DensityVolume v = DensityVolume::load(path, "density[1]", BadVoxelPolicy::Refuse);
    EXPECT_EQ(v.label(), path + ":density[1]");
    EXPECT_EQ(v.maxValue(), 0.9f);
}

} // namespace density_volume_test
} // namespace zeta
