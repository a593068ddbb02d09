#include "core/parallel_for.h"
#include "render/arena.h"
#include "render/shadow_map.h"
#include "integrate/shadow_march.h"
#include "support/test_volumes.h"
#include "support/tree_voxels.h"
#include "vdb/density_volume.h"
#include "vdb/span_topology.h"
#include "zeta/error.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>

#include <cmath>
#include <limits>
#include <random>

namespace zeta {
namespace shadow_map_test {

using openvdb::Vec3d;

/// The reference: the exact shadow march over every sample of the tree at a step far finer
/// than any map's spacing, with the render's trilinear sampler.
using ReferenceMarcher = ShadowMarcher<TrilinearSampler<TreeVoxels>, DenseSpans>;
/// The density as the render samples it, for the map's first stretch toward the light.
using Density = TrilinearSampler<TreeVoxels>;
/// A step (voxels) whose midpoint rule is far within the maps' errors (theirs at spacing 1/2 are
/// near 3e-2 on the plume; this one's, second order too, 1/100 of that).
constexpr double kReferenceStep = 0.05;

ReferenceMarcher
referenceMarcher(const openvdb::FloatGrid& grid, double step = kReferenceStep)
{
    openvdb::CoordBBox voxels = grid.evalActiveVoxelBoundingBox();
    voxels.expand(2);
    const openvdb::BBoxd box(voxels.min().asVec3d(), voxels.max().asVec3d());
    return ReferenceMarcher(TrilinearSampler<TreeVoxels>(TreeVoxels(grid.tree())), DenseSpans(), box, step, 0.0,
                            std::numeric_limits<double>::infinity());
}

/// smoke1's plume as the renders sample it (trilinear), with its span topology.
struct Plume {
    Plume() : smoke(load()), grid(smoke.grid()), topology(grid, SamplerKind::Trilinear) {}
    /// The index image of the unit world direction @a world toward a light.
    Vec3d toLight(const Vec3d& world) const { return grid.transform().baseMap()->applyInverseJacobian(world.unit()); }
    /// The reference march over the plume.
    ReferenceMarcher reference() const { return referenceMarcher(grid, kReferenceStep * smoke.minVoxelSize()); }

    DensityVolume smoke;
    const openvdb::FloatGrid& grid;
    SpanTopology topology;

private:
    static DensityVolume load()
    {
        test::initOpenVdb();
        return DensityVolume::load(std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", "", BadVoxelPolicy::Refuse, false);
    }
};

/// Points spread over the leaves of @a grid (where samples ask the map), from a fixed seed.
std::vector<Vec3d>
pointsIn(const openvdb::FloatGrid& grid, int count)
{
    std::vector<openvdb::Coord> origins;
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) origins.push_back(leaf->origin());
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> anyLeaf(0, origins.size() - 1);
    std::uniform_real_distribution<double> within(0.0, 8.0);
    std::vector<Vec3d> points;
    for (int k = 0; k < count; ++k) {
        const openvdb::Coord o = origins[anyLeaf(rng)];
        points.push_back(o.asVec3d() + Vec3d(within(rng), within(rng), within(rng)));
    }
    return points;
}

/// The root-mean-square difference of the map's D from the reference's at @a points.
double
rmsAgainstReference(const ShadowMap& map, const openvdb::FloatGrid& grid, ReferenceMarcher& reference,
                    const Vec3d& toLight, const std::vector<Vec3d>& points)
{
    Density density{TreeVoxels(grid.tree())};
    double sum = 0.0;
    std::uint64_t samples = 0;
    for (const Vec3d& p : points) {
        double D = 0.0;
        EXPECT_TRUE(map.depth(p, density, D)) << p;
        const double exact = reference.depth(p, toLight, std::numeric_limits<double>::infinity(), samples);
        sum += (D - exact) * (D - exact);
    }
    return std::sqrt(sum / double(points.size()));
}

TEST(ShadowMap, HoldsTheDepthThroughAHomogeneousBoxAtAnObliqueLight)
{
    test::initOpenVdb();
    const auto box = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {23, 23, 23}), 1.0f);
    const SpanTopology topology(*box, SamplerKind::Trilinear);
    const Vec3d toLight = Vec3d(1.0, 2.0, 3.0).unit();
    auto reference = referenceMarcher(*box);
    // Deep inside, D is linear in every direction: only the lines' midpoint rule across the
    // box's one-voxel trilinear face is left, O(spacing^2) of a D near 15.
    const Vec3d centre(11.5);
    std::uint64_t samples = 0;
    const double exact = reference.depth(centre, toLight, std::numeric_limits<double>::infinity(), samples);
    const auto map = makeShadowMap(topology, toLight, 0.5, 0.5);
    Density density{TreeVoxels(box->tree())};
    double D = 0.0;
    ASSERT_TRUE(map->depth(centre, density, D));
    EXPECT_NEAR(D, exact, 2e-3);
    // Near the faces the lines graze the box's edges, where D has a kink across the light: the
    // blend's error there halves at least with the spacing.
    const std::vector<Vec3d> points = pointsIn(*box, 400);
    const double coarse = rmsAgainstReference(*map, *box, reference, toLight, points);
    const double fine = rmsAgainstReference(*makeShadowMap(topology, toLight, 0.25, 0.25), *box,
                                            reference, toLight, points);
    EXPECT_LT(coarse, 0.03);
    EXPECT_LT(fine, coarse / 2.0) << coarse << " " << fine;
}

TEST(ShadowMap, ConvergesOnTheSmokePlumeAsTheSpacingFalls)
{
    const Plume plume;
    const openvdb::FloatGrid& grid = plume.grid;
    const SpanTopology& topology = plume.topology;
    const Vec3d toLight = plume.toLight(Vec3d(-1.0, 1.0, 1.0));
    auto reference = plume.reference();
    const std::vector<Vec3d> points = pointsIn(grid, 1000);
    std::vector<double> rms;
    for (const double spacing : {2.0, 1.0, 0.5}) {
        const auto map = makeShadowMap(topology, toLight, spacing, spacing);
        rms.push_back(rmsAgainstReference(*map, grid, reference, toLight, points));
    }
    // Second order where the density is smooth; at least first order across its edges.
    EXPECT_LT(rms[1], rms[0] / 2.0) << rms[0] << " " << rms[1];
    EXPECT_LT(rms[2], rms[1] / 2.0) << rms[1] << " " << rms[2];
}

/// At a node the first stretch is a whole spacing, so the map's D there is the midpoint march
/// from the node at the along spacing (its samples are the sweep's), whatever the spacings.
TEST(ShadowMap, AtItsNodesIsTheMidpointMarchAtTheAlongSpacing)
{
    const Plume plume;
    const openvdb::FloatGrid& grid = plume.grid;
    const SpanTopology& topology = plume.topology;
    const Vec3d toLight = plume.toLight(Vec3d(-1.0, 1.0, 1.0));
    const auto map = makeShadowMap(topology, toLight, 0.5, 1.0);
    auto march = referenceMarcher(grid, map->worldSpacing());
    Density density{TreeVoxels(grid.tree())};
    double largest = 0.0;
    for (const Vec3d& p : pointsIn(grid, 500)) {
        const Vec3d q = map->latticeOf(p);
        const Vec3d node = map->indexOf(Vec3d(std::round(q[0]), std::round(q[1]), std::round(q[2])));
        double D = 0.0;
        ASSERT_TRUE(map->depth(node, density, D)) << node;
        std::uint64_t samples = 0;
        const double exact = march.depth(node, toLight, std::numeric_limits<double>::infinity(), samples);
        // The nodes are floats: their rounding, and the node's own rounding to either plane.
        EXPECT_NEAR(D, exact, 1e-5 * exact + 1e-6) << node;
        largest = std::max(largest, exact);
    }
    EXPECT_GT(largest, 1.0);  // the nodes are in the smoke, not only around it
}

/// Along the light the map keeps only its quadrature's error. With the light along an index axis
/// the nodes fall on the voxels' planes: across the light D is bilinear between them, so the
/// blend is exact, and along it the density is linear in each step, so the midpoint rule is too:
/// all that is left is the floats' rounding. (Blending D linearly between the planes, as eight
/// corners did, erred 5.4e-3 here, more than the march from the point at the same step, 3.4e-3.)
TEST(ShadowMap, AlongAnIndexAxisItIsExactWhereTheMarchAtItsStepIsNot)
{
    const Plume plume;
    const openvdb::FloatGrid& grid = plume.grid;
    const SpanTopology& topology = plume.topology;
    const Vec3d toLight = plume.toLight(Vec3d(0.0, 0.0, 1.0));
    auto reference = plume.reference();
    const std::vector<Vec3d> points = pointsIn(grid, 1000);
    const auto map = makeShadowMap(topology, toLight, 0.5, 1.0);
    const double mapped = rmsAgainstReference(*map, grid, reference, toLight, points);
    auto march = referenceMarcher(grid, map->worldSpacing());
    double sum = 0.0;
    std::uint64_t samples = 0;
    for (const Vec3d& p : points) {
        const double d = march.depth(p, toLight, std::numeric_limits<double>::infinity(), samples) -
                         reference.depth(p, toLight, std::numeric_limits<double>::infinity(), samples);
        sum += d * d;
    }
    const double marched = std::sqrt(sum / double(points.size()));
    EXPECT_LT(mapped, 0.01 * marched) << mapped << " " << marched;
}

/// Columns are swept by whichever thread reads them first: lookups from two threads at once,
/// racing to sweep the same columns, answer what one thread's do, to the bit.
TEST(ShadowMap, IsTheSameWhicheverThreadsSweepItsColumns)
{
    test::initOpenVdb();
    const auto grid = test::sparseIslands(5);
    const SpanTopology topology(*grid, SamplerKind::Trilinear);
    const Vec3d toLight = Vec3d(-0.3, 1.0, 0.2).unit();
    const std::vector<Vec3d> points = pointsIn(*grid, 5000);
    const auto lookups = [&](const ShadowMap& map, int threads) {
        std::vector<double> D(points.size(), -1.0);
        runInArena(threads, [&](int) {
            parallelFor(tbb::blocked_range<std::size_t>(0, points.size(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
                Density density{TreeVoxels(grid->tree())};
                for (std::size_t i = r.begin(); i < r.end(); ++i) {
                    if (!map.depth(points[i], density, D[i])) D[i] = -2.0;
                }
            });
            return 0;
        });
        return D;
    };
    const auto one = makeShadowMap(topology, toLight, 0.5, 0.5);
    const auto two = makeShadowMap(topology, toLight, 0.5, 0.5);
    EXPECT_EQ(one->columnsSwept(), 0u);
    const std::vector<double> a = lookups(*one, 1), b = lookups(*two, 2);
    EXPECT_GT(one->columnsSwept(), 0u);
    EXPECT_EQ(one->columnsSwept(), two->columnsSwept());
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_GE(a[i], 0.0) << points[i];
        EXPECT_EQ(a[i], b[i]) << points[i];
    }
}

TEST(ShadowMap, PointsItDoesNotCoverMarchExactly)
{
    test::initOpenVdb();
    const auto box = test::voxelBox(openvdb::CoordBBox({0, 0, 0}, {7, 7, 7}), 2.0f);
    const SpanTopology topology(*box, SamplerKind::Trilinear);
    const Vec3d toLight(0.0, 0.0, 1.0);
    const auto map = makeShadowMap(topology, toLight, 0.5, 0.5);
    // Far below the box, in the light's path through it: no block there, so the march runs.
    const Vec3d below(3.5, 3.5, -40.0);
    Density density{TreeVoxels(box->tree())};
    double D = 0.0;
    EXPECT_FALSE(map->depth(below, density, D));
    const openvdb::BBoxd support(Vec3d(-1.0), Vec3d(8.0));
    MappedShadowDepth<ReferenceMarcher> mapped(*map, referenceMarcher(*box, 0.5), toLight, support,
                                               SamplerKind::Trilinear, std::numeric_limits<double>::infinity());
    ReferenceMarcher marcher = referenceMarcher(*box, 0.5);
    std::uint64_t samples = 0;
    EXPECT_EQ(mapped(below), marcher.depth(below, toLight, std::numeric_limits<double>::infinity(), samples));
    EXPECT_EQ(mapped.samples(), samples);
    EXPECT_GT(samples, 0u);
    // Inside, the map answers and nothing is marched.
    const double inside = mapped(Vec3d(3.5));
    EXPECT_NEAR(inside, 2.0 * 3.5 + 1.0, 0.05);  // 3.5 voxels of 2, then the trilinear ramp to 0: 1
    EXPECT_EQ(mapped.samples(), samples);
    // Past the stop depth the light is blocked, as the march says it.
    MappedShadowDepth<ReferenceMarcher> stopped(*map, referenceMarcher(*box, 0.5), toLight, support,
                                                SamplerKind::Trilinear, 1.0);
    EXPECT_EQ(stopped(Vec3d(3.5)), std::numeric_limits<double>::infinity());
}

TEST(ShadowMap, AnEmptyMaskStoresNothingAndAnswersNowhere)
{
    test::initOpenVdb();
    const auto empty = openvdb::FloatGrid::create(0.0f);
    const SpanTopology topology(*empty, SamplerKind::Trilinear);
    const auto map = makeShadowMap(topology, Vec3d(0.0, 1.0, 0.0), 0.5, 0.5);
    EXPECT_EQ(map->blockCount(), 0u);
    Density density{TreeVoxels(empty->tree())};
    double D = 0.0;
    EXPECT_FALSE(map->depth(Vec3d(0.0), density, D));
}

TEST(ShadowMap, AVolumeTooFarFromTheOriginForItsLatticeIsRefused)
{
    test::initOpenVdb();
    auto far = openvdb::FloatGrid::create(0.0f);
    far->tree().setValue(openvdb::Coord(1 << 29, 0, 0), 1.0f);
    const SpanTopology topology(*far, SamplerKind::Trilinear);
    try {
        makeShadowMap(topology, Vec3d(1.0, 0.0, 0.0), 0.25, 0.25);
        ADD_FAILURE() << "a lattice past 2^30 nodes was swept";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--shadows map: the volume lies too far"), std::string::npos) << e.what();
    }
    // At a coarse spacing the same voxel is within reach.
    EXPECT_GT(makeShadowMap(topology, Vec3d(1.0, 0.0, 0.0), 4.0, 4.0)->blockCount(), 0u);
}

} // namespace shadow_map_test
} // namespace zeta
