/// The leaf-level span walk: for every ray, the spans are ordered, disjoint, inside [0, tMax],
/// and cover every point where the sampler reads a value other than the background.
/// Each test pins one edge case of the walk (signed zeros, grazing faces, tile aprons, ...).

#include "support/test_volumes.h"
#include "support/tree_voxels.h"
#include "support/ulp.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "vdb/span_walker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

namespace zeta {
namespace span_walker_test {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::Vec3d;


/// Voxels along a leaf node's edge.
constexpr double kLeafSide = 8.0;

/// Evenly spaced sample times per ray, on top of the exact boundary crossings.
constexpr int kSamplesPerRay = 10000;

using test::above;
using test::below;

const char*
name(SamplerKind kind)
{
    return kind == SamplerKind::Nearest ? "nearest" : "trilinear";
}

/// What one ray's walk gave, and what the dense sampling of the ray saw.
struct RayCheck {
    std::vector<Span> spans;
    int valueSamples = 0;  ///< samples that read a value other than the background
    int uncovered = 0;     ///< of which outside every span

    bool covers(double t) const
    {
        for (const Span& s : spans) {
            if (s.t0 <= t && t < s.t1) return true;
        }
        return false;
    }
    double spanLength() const
    {
        double sum = 0.0;
        for (const Span& s : spans) sum += s.t1 - s.t0;
        return sum;
    }
};

/// Times in [0, tMax) to sample: an even grid, plus every crossing of a half-integer plane
/// (the nearest and trilinear boundaries) and the doubles either side of it.
std::vector<double>
sampleTimes(const Vec3d& origin, const Vec3d& dir, double tMax)
{
    std::vector<double> times;
    for (int k = 0; k < kSamplesPerRay; ++k) times.push_back(tMax * k / kSamplesPerRay);
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0) continue;
        const double lo = std::min(origin[a], origin[a] + dir[a] * tMax);
        const double hi = std::max(origin[a], origin[a] + dir[a] * tMax);
        for (double plane = std::floor(2.0 * lo) / 2.0; plane <= hi; plane += 0.5) {
            const double t = (plane - origin[a]) / dir[a];
            for (const double s : {below(t), t, above(t)}) {
                if (s >= 0.0 && s < tMax) times.push_back(s);
            }
        }
    }
    return times;
}

std::string
describe(const std::vector<Span>& spans)
{
    std::ostringstream os;
    os.precision(17);
    for (const Span& s : spans) os << " [" << s.t0 << ", " << s.t1 << ")";
    return spans.empty() ? std::string(" none") : os.str();
}

template <typename SamplerT>
void
sampleRay(const openvdb::FloatGrid& grid, SamplerT sampler, const Vec3d& origin, const Vec3d& dir, double tMax,
          RayCheck& r)
{
    const double background = grid.background();
    std::ostringstream firstMiss;
    firstMiss.precision(17);
    for (const double t : sampleTimes(origin, dir, tMax)) {
        const Vec3d p = origin + dir * t;
        const double v = sampler(p);
        if (v == background) continue;
        ++r.valueSamples;
        if (r.covers(t)) continue;
        if (r.uncovered++ == 0) firstMiss << "t = " << t << " at " << p << " reads " << v;
    }
    EXPECT_EQ(r.uncovered, 0) << r.uncovered << " non-background samples outside every span, first "
                              << firstMiss.str() << "; spans:" << describe(r.spans);
}

/// Walk one ray and check its spans against the sampler of the topology's kind.
RayCheck
checkRay(const openvdb::FloatGrid& grid, const SpanTopology& topology, const Vec3d& origin, const Vec3d& dir,
         double tMax)
{
    RayCheck r;
    SpanWalker walker(topology);
    walker.start(origin, dir, tMax);
    while (auto s = walker.next()) r.spans.push_back(*s);

    for (std::size_t k = 0; k < r.spans.size(); ++k) {
        const Span& s = r.spans[k];
        EXPECT_LE(0.0, s.t0) << "span " << k << ":" << describe(r.spans);
        EXPECT_LT(s.t0, s.t1) << "span " << k << ":" << describe(r.spans);
        EXPECT_LE(s.t1, tMax) << "span " << k << ":" << describe(r.spans);
        if (k > 0) EXPECT_LE(r.spans[k - 1].t1, s.t0) << "spans " << k - 1 << ", " << k << ":" << describe(r.spans);
    }
    if (topology.sampler() == SamplerKind::Nearest) {
        sampleRay(grid, NearestSampler<TreeVoxels>(TreeVoxels(grid.tree())), origin, dir, tMax, r);
    } else {
        sampleRay(grid, TrilinearSampler<TreeVoxels>(TreeVoxels(grid.tree())), origin, dir, tMax, r);
    }
    return r;
}

/// A grid with the span topologies of both samplers, built once per test.
class Walkable {
public:
    explicit Walkable(openvdb::FloatGrid::Ptr grid)
        : mGrid(std::move(grid)), mTrilinear(*mGrid, SamplerKind::Trilinear), mNearest(*mGrid, SamplerKind::Nearest)
    {
    }

    const SpanTopology& topology(SamplerKind kind) const
    {
        return kind == SamplerKind::Nearest ? mNearest : mTrilinear;
    }

    RayCheck check(SamplerKind kind, const Vec3d& origin, const Vec3d& dir, double tMax) const
    {
        std::ostringstream what;
        what.precision(17);
        what << name(kind) << " ray " << origin << " + t " << dir << ", tMax " << tMax;
        SCOPED_TRACE(what.str());
        return checkRay(*mGrid, topology(kind), origin, dir, tMax);
    }

    /// Check the ray under both samplers; returns how many samples saw a value, per sampler.
    struct Seen {
        int trilinear = 0, nearest = 0;
    };
    Seen checkBoth(const Vec3d& origin, const Vec3d& dir, double tMax) const
    {
        return {check(SamplerKind::Trilinear, origin, dir, tMax).valueSamples,
                check(SamplerKind::Nearest, origin, dir, tMax).valueSamples};
    }

    const openvdb::FloatGrid& grid() const { return *mGrid; }

private:
    openvdb::FloatGrid::Ptr mGrid;
    SpanTopology mTrilinear, mNearest;
};

/// Unit vector along axis @a a, with sign @a s.
Vec3d
axisDir(int a, double s)
{
    Vec3d d(0.0);
    d[a] = s;
    return d;
}

/// How far before the data axis-aligned rays start, and how long they run.
constexpr double kLeadIn = 20.0;

/// Check rays along +/-axis through @a through, for every axis, under both samplers; each
/// runs over [centre - extent/2, centre + extent/2] on its axis, plus kLeadIn either side.
Walkable::Seen
checkAxisRays(const Walkable& w, const Vec3d& through, double centre, double extent)
{
    Walkable::Seen seen;
    for (int a = 0; a < 3; ++a) {
        for (const double s : {1.0, -1.0}) {
            Vec3d origin = through;
            origin[a] = centre - s * (extent / 2 + kLeadIn);
            const Walkable::Seen r = w.checkBoth(origin, axisDir(a, s), extent + 2 * kLeadIn);
            seen.trilinear += r.trilinear;
            seen.nearest += r.nearest;
        }
    }
    return seen;
}

TEST(SpanWalker, TheBitmapWalkGivesTheIntersectorsSpans)
{
    test::initOpenVdb();
    // Blobs with gaps between them, leaves and tiles, so rays cross several spans.
    auto grid = test::fogSphere(12.0f, openvdb::Vec3f(0.0f));
    grid->tree().merge(test::fogSphere(9.0f, openvdb::Vec3f(40.0f, 3.0f, -5.0f))->tree());
    grid->tree().addTile(1, Coord(-48, 0, 0), 0.5f, true);
    grid->tree().addTile(2, Coord(128, 0, 0), 0.25f, true);
    for (const SamplerKind kind : {SamplerKind::Nearest, SamplerKind::Trilinear}) {
        const SpanTopology topology(*grid, kind);
        ASSERT_NE(topology.occupancy(), nullptr) << name(kind);
        SpanWalker walker(topology);
        // OpenVDB's own walk of the same mask, and its box.
        SpanTopology::Intersector intersector(topology.mask(), /*dilationCount=*/0);
        ASSERT_EQ(intersector.bbox(), topology.bbox()) << name(kind);
        EXPECT_EQ(topology.intersector(), nullptr) << name(kind) << ": made though the bitmap serves";
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        int spans = 0;
        for (int n = 0; n < 2000; ++n) {
            // From outside the blobs towards a point among them.
            const Vec3d origin = Vec3d(20.0, 0.0, 0.0) + Vec3d(u(rng), u(rng), u(rng)).unitSafe() * 150.0;
            const Vec3d target(u(rng) * 50.0 + 10.0, u(rng) * 15.0, u(rng) * 15.0);
            const Vec3d dir = (target - origin).unitSafe();
            const double tMax = 400.0;
            walker.start(origin, dir, tMax);
            const SpanTopology::Ray ray(origin + Vec3d(spanWalkShift(kind)), dir, 0.0, tMax);
            std::vector<Span> expected;
            if (intersector.setIndexRay(ray)) {
                double t0, t1;
                while (intersector.march(t0, t1)) {
                    const double pad = SpanWalker::kSpanPaddingVoxels;
                    const double a = std::max(0.0, t0 - pad), b = std::min(tMax, t1 + pad);
                    if (b > a) expected.push_back(Span{a, b});
                }
            }
            std::vector<Span> got;
            while (const auto s = walker.next()) got.push_back(*s);
            ASSERT_EQ(got.size(), expected.size()) << name(kind) << " ray " << n;
            for (std::size_t k = 0; k < got.size(); ++k) {
                EXPECT_NEAR(got[k].t0, expected[k].t0, 1e-9) << name(kind) << " ray " << n << " span " << k;
                EXPECT_NEAR(got[k].t1, expected[k].t1, 1e-9) << name(kind) << " ray " << n << " span " << k;
            }
            spans += int(got.size());
        }
        EXPECT_GT(spans, 1000) << name(kind) << ": the rays should cross the volume";
    }
}

TEST(SpanWalker, SingleVoxelAxisRaysBothDirections)
{
    const Coord v(3, 4, 5);
    const Walkable w(test::voxelBox(CoordBBox(v, v), 1.0f));
    // Offsets across the voxel's reach: nearest owns [-1/2, 1/2), trilinear (-1, 1).
    const double offsets[] = {below(-1.0), -1.0, above(-1.0), -0.75, below(-0.5), -0.5, 0.0,
                              0.25,        below(0.5), 0.5,   0.99,  below(1.0),  1.0};
    int trilinearSeen = 0, nearestSeen = 0;
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (const double ob : offsets) {
            for (const double oc : {0.0, 0.4, -0.9}) {
                for (const double s : {1.0, -1.0}) {
                    Vec3d origin = v.asVec3d();
                    origin[a] -= s * kLeadIn;
                    origin[b] += ob;
                    origin[c] += oc;
                    const Walkable::Seen r = w.checkBoth(origin, axisDir(a, s), 2 * kLeadIn);
                    trilinearSeen += r.trilinear;
                    nearestSeen += r.nearest;
                }
            }
        }
    }
    EXPECT_GT(trilinearSeen, 0);
    EXPECT_GT(nearestSeen, 0);
}

TEST(SpanWalker, SignedZeroDirectionComponentsOnLeafFaces)
{
    // Voxels on the lower faces of their leaf: the nearest walk's shifted leaf face is then
    // the lower face of voxel 0's ownership, y = -1/2, and so the ray's own plane.
    const Walkable w(test::voxelBox(CoordBBox(Coord(0), Coord(2)), 1.0f));
    const double across[] = {-1.0, above(-1.0), -0.5, below(-0.5), 0.0, 1.0, below(2.5), 2.5, 3.0};
    int nearestSeen = 0;
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (const double zb : {0.0, -0.0}) {
            for (const double zc : {0.0, -0.0}) {
                for (const double s : {1.0, -1.0}) {
                    for (const double ob : across) {
                        Vec3d origin(1.0), dir;
                        origin[a] = 1.0 - s * kLeadIn;
                        origin[b] = ob;
                        origin[c] = 1.0;
                        dir[a] = s;
                        dir[b] = zb;
                        dir[c] = zc;
                        nearestSeen += w.checkBoth(origin, dir, 2 * kLeadIn).nearest;
                    }
                }
            }
        }
    }
    EXPECT_GT(nearestSeen, 0);
}

TEST(SpanWalker, GrazingRaysAlongLeafFaces)
{
    // A box not aligned to leaves: leaf faces at 0, 8, 16 cut through it, box faces between.
    const CoordBBox box(Coord(3, -5, 7), Coord(21, 12, 18));
    const Walkable w(test::voxelBox(box, 0.5f));
    const double ys[] = {-8.0, -6.0, -5.5, below(-5.5), -5.0, -0.5, 0.0, 7.5, 8.0, below(8.0), 12.5, 13.0, 16.0};
    const double zs[] = {6.0, 6.5, 7.5, 8.0, 15.5, 16.0, 18.5, 19.0};
    int trilinearSeen = 0, nearestSeen = 0;
    for (const double y : ys) {
        for (const double z : zs) {
            for (const double s : {1.0, -1.0}) {
                // Along x, grazing the planes y and z; along z, grazing y and x = z's value.
                const Walkable::Seen alongX = w.checkBoth(Vec3d(12.0 - s * 30.0, y, z), axisDir(0, s), 60.0);
                const Walkable::Seen alongZ = w.checkBoth(Vec3d(z, y, 12.0 - s * 30.0), axisDir(2, s), 60.0);
                trilinearSeen += alongX.trilinear + alongZ.trilinear;
                nearestSeen += alongX.nearest + alongZ.nearest;
            }
        }
    }
    EXPECT_GT(trilinearSeen, 0);
    EXPECT_GT(nearestSeen, 0);
}

TEST(SpanWalker, GrazingRaysAlongTileFaces)
{
    const CoordBBox tiles(Coord(0), Coord(15));
    const Walkable w(test::tileBox(tiles, 0.5f));
    ASSERT_EQ(w.grid().tree().leafCount(), 0u) << "the box must be tiles only";
    // tileMin - 1 bounds the trilinear apron, tileMin - 1/2 the nearest ownership.
    const double faces[] = {-1.0, above(-1.0), -0.5, below(-0.5), 0.0, 8.0, 15.0, 15.5, below(16.0), 16.0, 16.5};
    int trilinearSeen = 0, nearestSeen = 0;
    for (const double y : faces) {
        for (const double z : {-0.5, 0.0, 7.5, 8.0, 15.5}) {
            for (const double zero : {0.0, -0.0}) {
                for (const double s : {1.0, -1.0}) {
                    const Walkable::Seen r = w.checkBoth(Vec3d(8.0 - s * 30.0, y, z), Vec3d(s, zero, zero), 60.0);
                    trilinearSeen += r.trilinear;
                    nearestSeen += r.nearest;
                }
            }
        }
    }
    EXPECT_GT(trilinearSeen, 0);
    EXPECT_GT(nearestSeen, 0);
}

TEST(SpanWalker, TrilinearApronAroundTileIsCovered)
{
    const Walkable w(test::tileBox(CoordBBox(Coord(0), Coord(15)), 0.5f));
    ASSERT_EQ(w.grid().tree().leafCount(), 0u);
    const auto& mask = w.topology(SamplerKind::Trilinear).mask().tree();
    // The apron shell: faces, edges and corners of the box grown by one.
    for (const Coord& c : {Coord(-1, 8, 8), Coord(16, 8, 8), Coord(8, -1, 8), Coord(-1, -1, 8), Coord(-1, -1, -1),
                           Coord(16, 16, 16)}) {
        EXPECT_TRUE(mask.isValueOn(c)) << "apron voxel " << c;
    }
    EXPECT_TRUE(mask.isValueOn(Coord(-8, 8, 8))) << "the apron fills the touching leaf block";
    EXPECT_FALSE(mask.isValueOn(Coord(-9, 8, 8))) << "the apron is one leaf block thick";
    EXPECT_FALSE(mask.isValueOn(Coord(-9, -9, -9)));
    // Rays through the slab (tileMin - 1, tileMin) on a face, an edge and a corner.
    for (const Vec3d& p : {Vec3d(-0.5, 8.0, 8.0), Vec3d(-0.5, -0.5, 8.0), Vec3d(-0.25, -0.75, -0.5)}) {
        for (int a = 0; a < 3; ++a) {
            if (p[a] >= 0.0) continue;  // only rays that stay inside the slab on axis a
            const int b = (a + 1) % 3;
            const RayCheck r = w.check(SamplerKind::Trilinear, p - axisDir(b, 30.0), axisDir(b, 1.0), 60.0);
            EXPECT_GT(r.valueSamples, 0) << "the apron slab must read density at " << p;
            EXPECT_FALSE(r.spans.empty());
        }
    }
}

TEST(SpanWalker, ApronOfRootTileIsCubesOf128)
{
    // A 4096^3 root tile: its shell of leaf blocks would be 6 * 514^2 of them.
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().addTile(3, Coord(0), 0.5f, true);
    const SpanTopology topology(*grid, SamplerKind::Trilinear);
    const auto& mask = topology.mask().tree();
    EXPECT_EQ(mask.leafCount(), 0u);
    for (const Coord& c : {Coord(-1, 2048, 2048), Coord(-128, 2048, 2048), Coord(4096, 4096, 4096), Coord(-128)}) {
        EXPECT_TRUE(mask.isValueOn(c)) << "apron voxel " << c;
    }
    EXPECT_FALSE(mask.isValueOn(Coord(-129, 2048, 2048)));
    EXPECT_FALSE(mask.isValueOn(Coord(4096 + 128)));
}

TEST(SpanWalker, ApronBetweenAdjacentTilesSplitsNoTile)
{
    // 8^3 tiles of 128^3 side by side: only the block of 1024^3 has an outside. A fill across
    // a neighbour tile would split it into a node of 4096 entries, as would leaf blocks where
    // the mask has no node (a damaged file's 2,000 tiles took 600 MB that way).
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    for (int x = 0; x < 1024; x += 128) {
        for (int y = 0; y < 1024; y += 128) {
            for (int z = 0; z < 1024; z += 128) grid->tree().addTile(2, Coord(x, y, z), 0.5f, true);
        }
    }
    const SpanTopology topology(*grid, SamplerKind::Trilinear);
    const auto& mask = topology.mask().tree();
    EXPECT_EQ(mask.leafCount(), 0u);
    // The root and the 8 upper nodes the shell reaches; no lower node at all.
    EXPECT_EQ(mask.nonLeafCount(), 1u + 8u);
    EXPECT_TRUE(mask.isValueOn(Coord(-128, 500, 500)));
    EXPECT_FALSE(mask.isValueOn(Coord(-129, 500, 500)));
    EXPECT_TRUE(mask.isValueOn(Coord(1024 + 127)));
    EXPECT_FALSE(mask.isValueOn(Coord(1024 + 128, 500, 500)));
}

TEST(SpanWalker, ApronOfLargeTileBesideLeavesIsLeafBlocks)
{
    // Where the mask already has a node (leaves beside a 128^3 tile), the apron stays one leaf
    // block thick: the walk skips the rest of that node as before.
    test::initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().addTile(2, Coord(128, 0, 0), 0.5f, true);
    grid->tree().setValue(Coord(64, 64, 64), 0.5f);
    const SpanTopology topology(*grid, SamplerKind::Trilinear);
    const auto& mask = topology.mask().tree();
    EXPECT_TRUE(mask.isValueOn(Coord(120, 10, 10)));
    EXPECT_FALSE(mask.isValueOn(Coord(119, 10, 10))) << "the apron is one leaf block thick";
    EXPECT_TRUE(mask.isValueOn(Coord(63, 63, 63))) << "the voxel's own apron";
}

TEST(SpanWalker, DiagonalRayClipsOnlyCornerOfVoxelReach)
{
    // v on a leaf corner: the corner of its trilinear reach, (v-1, v)^3, lies in a leaf that
    // only the vertex neighbours of the 26-neighbourhood dilation reach.
    const Coord v(16, 16, 16);
    const Walkable w(test::voxelBox(CoordBBox(v, v), 1.0f));
    ASSERT_EQ(w.grid().tree().probeConstLeaf(Coord(15, 15, 15)), nullptr);
    /// How deep into the reach the rays cut (from the far corner, in voxels per axis).
    constexpr double kCornerDepth = 0.05;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3d s((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
        const Vec3d p = v.asVec3d() + s * (1.0 - kCornerDepth);
        // Perpendicular to the corner's diagonal: inside the reach only near p.
        for (const Vec3d& d : {Vec3d(s[1], -s[0], 0.0), Vec3d(0.0, s[2], -s[1])}) {
            const Vec3d dir = d / d.length();
            const Walkable::Seen seen = w.checkBoth(p - dir * 10.0, dir, 20.0);
            EXPECT_GT(seen.trilinear, 0) << "the ray must cut the reach near corner " << s;
        }
    }
}

TEST(SpanWalker, DiagonalRayThroughLeafCorners)
{
    // Along (1,1,1) through v the ray crosses leaf corners exactly: three-way DDA ties.
    const Coord v(16, 16, 16);
    const Walkable w(test::voxelBox(CoordBBox(v, v.offsetBy(1)), 1.0f));
    for (const double s : {1.0, -1.0}) {
        const Vec3d dir = Vec3d(s) / std::sqrt(3.0);
        const Walkable::Seen seen = w.checkBoth(v.asVec3d() - dir * 30.0, dir, 60.0);
        EXPECT_GT(seen.trilinear, 0);
        EXPECT_GT(seen.nearest, 0);
    }
}

TEST(SpanWalker, RayStartingInsideLeaf)
{
    const Walkable w(test::voxelBox(CoordBBox(Coord(3, -5, 7), Coord(21, 12, 18)), 0.5f));
    const Vec3d inside(10.3, 2.2, 12.7);
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int n = 0; n < 12; ++n) {
        const Vec3d dir = Vec3d(g(rng), g(rng), g(rng)).unit();
        for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
            const RayCheck r = w.check(kind, inside, dir, 40.0);
            ASSERT_FALSE(r.spans.empty());
            EXPECT_EQ(r.spans.front().t0, 0.0) << name(kind) << ": the first span starts at the origin";
        }
    }
}

/// Two small boxes 200 voxels apart along x; the leaves between are absent.
openvdb::FloatGrid::Ptr
twoIslands()
{
    auto grid = test::voxelBox(CoordBBox(Coord(0), Coord(3)), 0.5f);
    auto acc = grid->getAccessor();
    for (auto it = CoordBBox(Coord(200, 0, 0), Coord(203, 3, 3)).begin(); it; ++it) acc.setValueOn(*it, 0.8f);
    for (auto it = CoordBBox(Coord(200, 200, 0), Coord(203, 203, 3)).begin(); it; ++it) acc.setValueOn(*it, 0.3f);
    return grid;
}

TEST(SpanWalker, TwoIslandsFarApartGiveTwoSpans)
{
    const Walkable w(twoIslands());
    const Vec3d origin(-20.0, 1.5, 1.5);
    const double tMax = 250.0;
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        const RayCheck r = w.check(kind, origin, Vec3d(1, 0, 0), tMax);
        EXPECT_EQ(r.spans.size(), 2u) << name(kind);
        EXPECT_GT(r.valueSamples, 0);
        EXPECT_FALSE(r.covers(120.0)) << name(kind) << ": the gap between the islands is skipped";
        // Each island costs at most two leaves along the ray, each span two paddings.
        EXPECT_LE(r.spanLength(), 2 * (2 * kLeafSide + 2 * SpanWalker::kSpanPaddingVoxels)) << name(kind);
    }
}

TEST(SpanWalker, IslandsTooFarApartForTheBitmapAreWalkedByTheIntersector)
{
    // 6,000 voxels apart on every axis: 750^3 blocks, past LeafOccupancy::kMaxBlocks.
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->tree().setValue(Coord(1, 1, 1), 1.0f);
    grid->tree().setValue(Coord(6001, 6001, 6001), 1.0f);
    const Walkable w(grid);
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        ASSERT_EQ(w.topology(kind).occupancy(), nullptr) << name(kind);
        ASSERT_NE(w.topology(kind).intersector(), nullptr) << name(kind);
        const Vec3d origin(-20.0, -20.0, -20.0), dir = Vec3d(1.0, 1.0, 1.0).unitSafe();
        const RayCheck r = w.check(kind, origin, dir, 12000.0);
        EXPECT_EQ(r.spans.size(), 2u) << name(kind);
        EXPECT_GT(r.valueSamples, 0) << name(kind);
    }
}

TEST(SpanWalker, WalksAfterTheMaskIsDroppedGiveTheSameSpans)
{
    // dropMask frees the tree where the bitmap serves, and keeps it where the walks need it.
    auto grid = test::fogSphere(12.0f, openvdb::Vec3f(0.0f));
    grid->tree().addTile(1, Coord(-48, 0, 0), 0.5f, true);
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        SpanTopology topology(*grid, kind);
        const std::size_t bytes = topology.memoryBytes();
        std::vector<std::vector<Span>> before;
        std::mt19937_64 rng(9);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        std::vector<std::pair<Vec3d, Vec3d>> rays;
        for (int n = 0; n < 200; ++n) rays.emplace_back(Vec3d(u(rng), u(rng), u(rng)).unitSafe() * 80.0, Vec3d(u(rng), u(rng), u(rng)));
        const auto walk = [&](const SpanTopology& t) {
            std::vector<std::vector<Span>> spans;
            SpanWalker walker(t);
            for (const auto& [origin, target] : rays) {
                walker.start(origin, (target * 10.0 - origin).unitSafe(), 200.0);
                spans.emplace_back();
                while (auto s = walker.next()) spans.back().push_back(*s);
            }
            return spans;
        };
        before = walk(topology);
        std::size_t spans = 0;
        for (const auto& b : before) spans += b.size();
        EXPECT_GT(spans, rays.size() / 2) << name(kind);
        topology.dropMask();
        EXPECT_FALSE(topology.holdsMask()) << name(kind);
        EXPECT_EQ(topology.memoryBytes(), bytes) << name(kind) << ": the stats report the mask as built";
        const auto after = walk(topology);
        ASSERT_EQ(after.size(), before.size());
        for (std::size_t r = 0; r < after.size(); ++r) {
            ASSERT_EQ(after[r].size(), before[r].size()) << name(kind) << " ray " << r;
            for (std::size_t k = 0; k < after[r].size(); ++k) {
                EXPECT_EQ(after[r][k].t0, before[r][k].t0) << name(kind) << " ray " << r;
                EXPECT_EQ(after[r][k].t1, before[r][k].t1) << name(kind) << " ray " << r;
            }
        }
    }
    auto far = openvdb::FloatGrid::create(0.0f);
    far->tree().setValue(Coord(1, 1, 1), 1.0f);
    far->tree().setValue(Coord(6001, 6001, 6001), 1.0f);
    SpanTopology kept(*far, SamplerKind::Trilinear);
    kept.dropMask();
    EXPECT_TRUE(kept.holdsMask()) << "no bitmap: the intersector walks the mask";
}

TEST(SpanWalker, ReversedRayGivesMirroredSpans)
{
    const Walkable w(twoIslands());
    const double tMax = 250.0;
    const Vec3d forwardOrigin(-20.0, 1.5, 1.5), dir(1, 0, 0);
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        const RayCheck forward = w.check(kind, forwardOrigin, dir, tMax);
        const RayCheck reversed = w.check(kind, forwardOrigin + dir * tMax, -dir, tMax);
        EXPECT_GT(reversed.valueSamples, 0);
        ASSERT_EQ(reversed.spans.size(), forward.spans.size()) << name(kind);
        // Leaf boxes do not depend on the direction: the spans mirror within their padding.
        const double slack = 4.0 * SpanWalker::kSpanPaddingVoxels;
        for (std::size_t k = 0; k < forward.spans.size(); ++k) {
            const Span& f = forward.spans[k];
            const Span& b = reversed.spans[forward.spans.size() - 1 - k];
            EXPECT_NEAR(b.t0, tMax - f.t1, slack) << name(kind) << " span " << k;
            EXPECT_NEAR(b.t1, tMax - f.t0, slack) << name(kind) << " span " << k;
        }
    }
}

TEST(SpanWalker, RayInsideBBoxMissingAllLeavesHasNoSpans)
{
    const Walkable w(twoIslands());
    // Between the islands, inside the box the intersector clips to: no leaf, no span.
    const Vec3d origins[] = {Vec3d(-20.0, 100.0, 1.5), Vec3d(100.0, -20.0, 1.5), Vec3d(-20.0, 20.0, 1.5)};
    const Vec3d dirs[] = {Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(1, 0.3, 0).unit()};
    for (int n = 0; n < 3; ++n) {
        for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
            const RayCheck r = w.check(kind, origins[n], dirs[n], 250.0);
            EXPECT_TRUE(r.spans.empty()) << name(kind) << " ray " << n << ":" << describe(r.spans);
        }
    }
}

TEST(SpanWalker, Level1TileWalkedAsOneSpan)
{
    const Walkable w(test::tileBox(CoordBBox(Coord(0), Coord(127)), 0.25f));
    ASSERT_EQ(w.grid().tree().leafCount(), 0u);
    auto tile = w.grid().tree().cbeginValueOn();
    ASSERT_TRUE(tile && tile.isTileValue());
    ASSERT_EQ(tile.getVoxelCount(), openvdb::Index64(128) * 128 * 128) << "one 128^3 tile";

    const Walkable::Seen centre = checkAxisRays(w, Vec3d(64.0), 64.0, 128.0);
    EXPECT_GT(centre.trilinear, 0);
    EXPECT_GT(centre.nearest, 0);
    for (const double face : {-1.0, above(-1.0), -0.5, 0.0, 127.5, below(128.0), 128.0}) {
        checkAxisRays(w, Vec3d(face, 64.0, face), 64.0, 128.0);
    }
    // Straight through the middle: leaves of the apron and the tile make one run.
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        const RayCheck r = w.check(kind, Vec3d(-20.0, 64.0, 64.0), Vec3d(1, 0, 0), 170.0);
        EXPECT_EQ(r.spans.size(), 1u) << name(kind) << ":" << describe(r.spans);
    }
    const Vec3d diag = Vec3d(1.0, 1.0, 1.0).unit();
    w.checkBoth(Vec3d(-10.0), diag, 240.0);
    w.checkBoth(Vec3d(-10.0, 130.0, -10.0), Vec3d(1.0, -1.0, 1.0).unit(), 240.0);
}

TEST(SpanWalker, NonBackgroundInactiveValuesAreCovered)
{
    auto grid = test::voxelBox(CoordBBox(Coord(0), Coord(1)), 0.5f);
    grid->tree().setValueOff(Coord(40, 1, 1), 0.7f);
    grid->tree().fill(CoordBBox(Coord(80, 0, 0), Coord(87, 7, 7)), 0.2f, /*active=*/false);
    const Walkable w(grid);
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        const RayCheck r = w.check(kind, Vec3d(-10.0, 1.0, 1.0), Vec3d(1, 0, 0), 110.0);
        EXPECT_EQ(r.spans.size(), 3u) << name(kind) << ":" << describe(r.spans);
        EXPECT_GT(r.valueSamples, 0);
    }
}

TEST(SpanWalker, SpansClippedToTMax)
{
    const Walkable w(test::voxelBox(CoordBBox(Coord(0), Coord(15)), 0.5f));
    for (const SamplerKind kind : {SamplerKind::Trilinear, SamplerKind::Nearest}) {
        // Ends in the middle of the box: the last span ends at tMax.
        const RayCheck r = w.check(kind, Vec3d(-10.0, 4.0, 4.0), Vec3d(1, 0, 0), 17.25);
        ASSERT_FALSE(r.spans.empty());
        EXPECT_EQ(r.spans.back().t1, 17.25) << name(kind);
        for (const double tMax : {0.0, -1.0}) {
            SpanWalker walker(w.topology(kind));
            walker.start(Vec3d(4.0), Vec3d(1, 0, 0), tMax);
            EXPECT_FALSE(walker.next().has_value()) << name(kind) << ": tMax " << tMax << " has no spans";
        }
    }
}

TEST(SpanWalker, RandomRaysThroughIslandsWithNonUnitDirections)
{
    // The renderer's index directions have length 1/voxelSize: times scale with it.
    const Walkable w(test::sparseIslands(7, 12, 120));
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int trilinearSeen = 0, nearestSeen = 0;
    for (int n = 0; n < 60; ++n) {
        const Vec3d target(120.0 * u(rng), 120.0 * u(rng), 120.0 * u(rng));
        const Vec3d dir = Vec3d(g(rng), g(rng), g(rng)).unit() * (0.5 + 2.5 * u(rng));
        const double reach = 120.0 / dir.length();  // time to cross the extent
        const Walkable::Seen seen = w.checkBoth(target - dir * reach, dir, 2.0 * reach);
        trilinearSeen += seen.trilinear;
        nearestSeen += seen.nearest;
    }
    EXPECT_GT(trilinearSeen, 0);
    EXPECT_GT(nearestSeen, 0);
}

} // namespace span_walker_test
} // namespace zeta
