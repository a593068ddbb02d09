/// makeFractalCloud: a small cloud (radius 48) is deterministic, holds values in (0, density]
/// only inside the sphere, holds exactly the point function fractalCloudValue everywhere (so
/// skipping empty blocks and leaves never drops a voxel), and bad settings name their option.

#include "zeta/error.h"
#include "zeta/fractal_cloud.h"

#include <openvdb/openvdb.h>

#include <tbb/task_arena.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace zeta {
namespace fractal_cloud_test {

using openvdb::Coord;

/// A cloud small enough for a test: radius 48, blobs about 16 voxels across.
FractalCloudSettings
small()
{
    FractalCloudSettings s;
    s.radius = 48;
    s.frequency = 1.0 / 32.0;
    s.octaves = 3;
    s.threshold = 0.3;
    return s;
}

/// True if @a a and @a b have the same active voxels with the same values, and the same tiles.
bool
sameGrid(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b)
{
    if (!a.tree().hasSameTopology(b.tree())) return false;
    for (auto it = a.tree().cbeginValueOn(); it; ++it) {
        if (b.tree().getValue(it.getCoord()) != *it) return false;
    }
    return true;
}

TEST(FractalCloud, SameSettingsGiveTheSameGrid)
{
    const auto a = makeFractalCloud(small());
    const auto b = makeFractalCloud(small());
    EXPECT_GT(a->activeVoxelCount(), 0u);
    EXPECT_TRUE(sameGrid(*a, *b));
}

TEST(FractalCloud, OneThreadGivesTheSameGridAsAllThreads)
{
    const auto all = makeFractalCloud(small());
    openvdb::FloatGrid::Ptr one;
    tbb::task_arena(1).execute([&] { one = makeFractalCloud(small()); });
    EXPECT_TRUE(sameGrid(*all, *one));
}

TEST(FractalCloud, DifferentSeedGivesADifferentGrid)
{
    FractalCloudSettings other = small();
    other.seed = small().seed + 1;
    const auto a = makeFractalCloud(small());
    const auto b = makeFractalCloud(other);
    EXPECT_GT(b->activeVoxelCount(), 0u);
    EXPECT_FALSE(sameGrid(*a, *b));
}

TEST(FractalCloud, ActiveValuesAreFiniteInZeroToDensityAndReachThePeak)
{
    FractalCloudSettings s = small();
    s.density = 2.5;
    const auto grid = makeFractalCloud(s);
    float lo = INFINITY, hi = -INFINITY;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(std::isfinite(*it)) << it.getCoord();
        lo = std::min(lo, *it);
        hi = std::max(hi, *it);
    }
    EXPECT_GT(lo, 0.0f);
    EXPECT_LE(hi, 2.5f);
    EXPECT_EQ(hi, 2.5f) << "the interior of a blob, away from the sphere's edge, holds the peak density";
    for (auto it = grid->tree().cbeginValueOff(); it; ++it) ASSERT_EQ(*it, 0.0f) << it.getCoord();
}

TEST(FractalCloud, NothingIsActiveOutsideTheSphere)
{
    const FractalCloudSettings s = small();
    const auto grid = makeFractalCloud(s);
    const double r2 = double(s.radius) * s.radius;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        // Every voxel of a tile or voxel lies in the open ball: check the box's far corner.
        double far2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double d = std::max(std::abs(double(box.min()[a])), std::abs(double(box.max()[a])));
            far2 += d * d;
        }
        ASSERT_LT(far2, r2) << box;
    }
    const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
    EXPECT_TRUE(openvdb::CoordBBox(Coord(-(s.radius - 1)), Coord(s.radius - 1)).isInside(bbox)) << bbox;
}

TEST(FractalCloud, GridHoldsThePointFunctionAtEveryVoxelSoSkippingDropsNothing)
{
    const FractalCloudSettings s = small();
    const auto grid = makeFractalCloud(s);
    const auto accessor = grid->getConstAccessor();
    // Every 3rd voxel of the sphere's box: every 8^3 leaf and 64^3 block the generator could
    // have skipped wrongly holds some of these.
    constexpr int kStride = 3;
    int nonzero = 0;
    for (int x = -s.radius; x <= s.radius; x += kStride) {
        for (int y = -s.radius; y <= s.radius; y += kStride) {
            for (int z = -s.radius; z <= s.radius; z += kStride) {
                const Coord ijk(x, y, z);
                const float expected = fractalCloudValue(s, ijk);
                ASSERT_EQ(accessor.getValue(ijk), expected) << ijk;
                ASSERT_EQ(accessor.isValueOn(ijk), expected > 0.0f) << ijk;
                nonzero += expected > 0.0f;
            }
        }
    }
    EXPECT_GT(nonzero, 100) << "the comparison must cover cloud, not only empty space";
}

TEST(FractalCloud, ActiveCountIsAFewPercentOfTheSphere)
{
    const FractalCloudSettings s = small();
    const auto grid = makeFractalCloud(s);
    const double sphere = 4.0 / 3.0 * M_PI * std::pow(double(s.radius), 3);
    const double fraction = double(grid->activeVoxelCount()) / sphere;
    // A threshold of 0.3 on fBm normalised to [-1, 1] keeps its upper tail: 5.5% measured for
    // seed 1 (seeds 1 to 6: 5.5% to 21%, a radius of 48 holds only a few blobs).
    EXPECT_GT(fraction, 0.02);
    EXPECT_LT(fraction, 0.25);
}

TEST(FractalCloud, LowerThresholdGrowsTheCloud)
{
    FractalCloudSettings lower = small();
    lower.threshold = small().threshold - 0.1;
    const auto a = makeFractalCloud(small());
    const auto b = makeFractalCloud(lower);
    EXPECT_GT(b->activeVoxelCount(), a->activeVoxelCount());
    for (auto it = a->tree().cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(b->tree().isValueOn(it.getCoord())) << "the cloud at a lower threshold contains it";
    }
}

TEST(FractalCloud, GridIsADensityFogVolumeWithTheVoxelSizeAndSettingsMetadata)
{
    FractalCloudSettings s = small();
    s.voxelSize = 0.25;
    const auto grid = makeFractalCloud(s);
    EXPECT_EQ(grid->getName(), "density");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(grid->background(), 0.0f);
    EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(0.25));
    EXPECT_EQ(grid->transform().indexToWorld(openvdb::Vec3d(0.0)), openvdb::Vec3d(0.0));
    EXPECT_EQ(grid->metaValue<std::string>("zeta:generator"), "fractal_cloud " + describe(s));
}

TEST(FractalCloud, ConstantFullyActiveLeavesArePrunedToTiles)
{
    FractalCloudSettings s = small();
    s.frequency = 1.0 / 64.0;  // blobs wide enough to hold whole constant leaves
    s.threshold = 0.0;
    const auto grid = makeFractalCloud(s);
    openvdb::Index64 tiles = 0;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) tiles += it.isTileValue();
    EXPECT_GT(tiles, 0u);
    for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
        float value = 0.0f;
        bool active = false;
        ASSERT_FALSE(leaf->isConstant(value, active) && active) << leaf->origin();
    }
}

/// Expects @a change to make validate() throw an InputError whose message names @a option.
void
expectRefused(const std::function<void(FractalCloudSettings&)>& change, const std::string& option)
{
    FractalCloudSettings s = small();
    change(s);
    try {
        validate(s);
        ADD_FAILURE() << option << ": accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
    }
    EXPECT_THROW(makeFractalCloud(s), InputError) << option;
}

TEST(FractalCloud, InvalidSettingsThrowInputErrorNamingTheOption)
{
    expectRefused([](auto& s) { s.radius = 0; }, "--radius");
    expectRefused([](auto& s) { s.radius = kMaxFractalCloudRadius + 1; }, "--radius");
    expectRefused([](auto& s) { s.falloff = 0.0; }, "--falloff");
    expectRefused([](auto& s) { s.falloff = 1.5; }, "--falloff");
    expectRefused([](auto& s) { s.octaves = 0; }, "--octaves");
    expectRefused([](auto& s) { s.octaves = 17; }, "--octaves");
    expectRefused([](auto& s) { s.frequency = 0.0; }, "--frequency");
    expectRefused([](auto& s) { s.frequency = NAN; }, "--frequency");
    expectRefused([](auto& s) { s.octaves = 6; }, "--octaves");  // 1/32 * 2^5: 1 cycle per voxel
    expectRefused([](auto& s) { s.frequency = 0.6; s.octaves = 1; }, "--frequency");
    expectRefused([](auto& s) { s.threshold = 1.0; }, "--threshold");
    expectRefused([](auto& s) { s.threshold = -1.5; }, "--threshold");
    expectRefused([](auto& s) { s.softness = 0.0; }, "--softness");
    expectRefused([](auto& s) { s.density = 0.0; }, "--density");
    expectRefused([](auto& s) { s.density = INFINITY; }, "--density");
    expectRefused([](auto& s) { s.voxelSize = -1.0; }, "--voxel-size");
}

TEST(FractalCloud, HighestOctaveAtHalfACyclePerVoxelIsAccepted)
{
    FractalCloudSettings s = small();
    s.octaves = 5;  // 1/32 * 2^4 = 0.5 cycles per voxel
    EXPECT_NO_THROW(validate(s));
    EXPECT_GT(makeFractalCloud(s)->activeVoxelCount(), 0u);
}

TEST(FractalCloud, ItsVelocityIsTheDriftPlusTheSwirlWhereTheMovedDensityCanArrive)
{
    FractalCloudSettings s = small();
    const openvdb::FloatGrid::Ptr density = makeFractalCloud(s);
    EXPECT_EQ(makeFractalCloudVelocity(s, *density), nullptr) << "no motion asked: no grid";
    s.drift = openvdb::Vec3d(2.0, 0.0, -1.0);
    const openvdb::Vec3SGrid::Ptr drift = makeFractalCloudVelocity(s, *density);
    ASSERT_TRUE(drift);
    EXPECT_EQ(drift->getName(), "vel");
    EXPECT_EQ(drift->tree().getValue(openvdb::Coord(5, 1, 7)), openvdb::Vec3s(2.0f, 0.0f, -1.0f));
    s.swirl = 0.25;
    const openvdb::Vec3SGrid::Ptr turning = makeFractalCloudVelocity(s, *density);
    // Every density voxel and the apron past its leaves carries drift + swirl (z, 0, -x).
    auto acc = turning->getConstAccessor();
    for (auto v = density->cbeginValueOn(); v; ++v) {
        for (const openvdb::Coord c : {v.getCoord(), v.getCoord().offsetBy(kCloudVelocityApron, 0, 0)}) {
            const openvdb::Vec3d want = s.drift + openvdb::Vec3d(c.z(), 0.0, -c.x()) * s.swirl;
            ASSERT_TRUE(acc.isValueOn(c)) << c;
            ASSERT_NEAR((openvdb::Vec3d(acc.getValue(c)) - want).length(), 0.0, 1e-5) << c;
        }
    }
    s.swirl = std::numeric_limits<double>::infinity();
    EXPECT_THROW(validate(s), InputError);
}

} // namespace fractal_cloud_test
} // namespace zeta
