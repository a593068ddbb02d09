/// Sparse and dense paths integrate the same samples: images agree to 1e-6 per channel.

#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace zeta {
namespace sparse_dense_test {

/// The agreement the project promises between the sparse and dense paths.
constexpr double kSparseDenseTolerance = 1e-6;

/// One rule-and-lattice variant the two paths must agree on.
struct Variant {
    const char* name;
    Quadrature quadrature;
    bool jitter;
};

const Variant kVariants[] = {
    {"riemann", Quadrature::Riemann, false}, {"max", Quadrature::Max, false},
    {"linear", Quadrature::Linear, false},   {"riemann jittered", Quadrature::Riemann, true},
    {"exact", Quadrature::Exact, false},
};

void
expectSparseMatchesDense(const DensityVolume& volume, test::EaSettings s, const std::string& what)
{
    for (const SamplerKind sampler : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        for (const Variant& v : kVariants) {
            if (v.quadrature == Quadrature::Exact && sampler != SamplerKind::Nearest) continue;
            s.sampler = sampler;
            s.quadrature = v.quadrature;
            s.jitter = v.jitter;
            s.dense = false;
            const RenderResult sparse = render(volume, s);
            s.dense = true;
            const RenderResult dense = render(volume, s);
            const auto d = compareImages(sparse.image, dense.image);
            const std::string name = std::string(sampler == SamplerKind::Nearest ? "nearest " : "trilinear ") + v.name;
            EXPECT_LE(d.maxAbs, kSparseDenseTolerance) << what << " (" << name << "): " << d.describe();
            // Not a vacuous comparison: the volume must show up in the image.
            EXPECT_GT(channelMean(dense.image, 3), 1e-4) << what << " (" << name << ") renders empty";
            EXPECT_LE(sparse.stats.samples, dense.stats.samples) << what << " (" << name << ")";
        }
    }
}

TEST(SparseDense, TilesOnlyBox)
{
    auto grid = test::tileBox(openvdb::CoordBBox({0, 0, 0}, {127, 127, 127}), 0.02f);
    ASSERT_EQ(grid->tree().leafCount(), 0u);
    test::EaSettings s = test::smallSettings();
    s.camera.eye = openvdb::Vec3d(150, 170, 300);
    expectSparseMatchesDense(test::volumeOf(grid), s, "tiles-only box");
}

TEST(SparseDense, BoxNotAlignedToLeaves)
{
    auto grid = test::voxelBox(openvdb::CoordBBox({3, -5, 7}, {21, 12, 18}), 0.3f);
    test::EaSettings s = test::smallSettings();
    s.camera.eye = openvdb::Vec3d(40, 30, 60);
    expectSparseMatchesDense(test::volumeOf(grid), s, "unaligned box");
}

TEST(SparseDense, FogSphereWithInteriorTiles)
{
    auto grid = test::fogSphere(40.0f, openvdb::Vec3f(5, -3, 2));
    openvdb::Index64 tiles = 0;
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) tiles += it.isTileValue() ? 1 : 0;
    ASSERT_GT(tiles, 0u) << "the sphere must have interior tiles";
    test::EaSettings s = test::smallSettings();
    s.extinction = 0.02;
    expectSparseMatchesDense(test::volumeOf(grid), s, "fog sphere");
}

TEST(SparseDense, SparseIslands)
{
    test::EaSettings s = test::smallSettings(80, 60);
    s.extinction = 0.5;
    s.camera.eye = openvdb::Vec3d(200, 140, 260);
    expectSparseMatchesDense(test::volumeOf(test::sparseIslands(7)), s, "sparse islands");
}

TEST(SparseDense, NonZeroBackgroundInsideTheBox)
{
    // Two islands in a grid whose background is a thin fog: gaps are integrated, not skipped.
    auto grid = openvdb::FloatGrid::create(0.01f);
    grid->tree().fill(openvdb::CoordBBox({0, 0, 0}, {9, 9, 9}), 0.5f, true);
    grid->tree().fill(openvdb::CoordBBox({60, 50, 40}, {75, 66, 49}), 0.8f, true);
    grid->setName("density");
    test::initOpenVdb();
    test::EaSettings s = test::smallSettings();
    s.camera.eye = openvdb::Vec3d(37, 33, 150);
    expectSparseMatchesDense(test::volumeOf(grid), s, "non-zero background");
}

TEST(SparseDense, NonUniformAffineTransform)
{
    auto grid = test::sparseIslands(3, 8, 60);
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(0.703, 0.703, 0.716));
    m.preRotate(openvdb::math::Y_AXIS, 0.4);
    m.postTranslate(openvdb::Vec3d(-8.44, 3.0, -24.1));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
    ASSERT_FALSE(grid->hasUniformVoxels());
    test::EaSettings s = test::smallSettings();
    expectSparseMatchesDense(test::volumeOf(grid), s, "non-uniform affine");
}

class RealFile : public ::testing::TestWithParam<std::string> {};

TEST_P(RealFile, SparseMatchesDense)
{
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/" + GetParam();
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    test::initOpenVdb();
    const DensityVolume volume = DensityVolume::load(path, "", BadVoxelPolicy::Refuse, /*levelSetToFog=*/true);
    test::EaSettings s = test::smallSettings(96, 72);
    s.extinction = 2.0 / (volume.minVoxelSize() * 40.0);  // a few mean free paths across
    expectSparseMatchesDense(volume, s, GetParam());
}

INSTANTIATE_TEST_SUITE_P(SharedAssets, RealFile,
                         ::testing::Values("smoke1.vdb", "sphere_levelset.vdb", "cube_levelset.vdb",
                                           "usd_density_heat.vdb"),
                         [](const auto& info) {
                             std::string n = info.param.substr(0, info.param.find('.'));
                             return n;
                         });

} // namespace sparse_dense_test
} // namespace zeta
