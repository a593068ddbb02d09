#pragma once
/// @file leaf_occupancy.h
/// @brief Which 8^3 blocks of a tree hold a leaf or lie in an active tile, as a bitmap whose
/// words are 32^3 regions, and the leaf-level spans of a ray through them:
/// VolumeRayIntersector::hits without the tree.

#include "core/convention.h"
#include "vdb/block_dda.h"

#include <openvdb/math/DDA.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace zeta {

/// @brief The index box VolumeRayIntersector clips rays to: the active nodes' boxes of
/// @a tree, padded to [origin, origin + dim] (what its constructor computes, without its
/// copy of the topology). Empty for a tree with nothing active.
template <typename TreeT>
openvdb::CoordBBox
intersectorBox(const TreeT& tree)
{
    openvdb::CoordBBox box;
    tree.root().evalActiveBoundingBox(box, /*visitVoxels=*/false);
    if (!box.empty()) box.max().offset(1);
    return box;
}

/// @brief A bit per 8^3 block of an index box: set where the tree has a leaf node there or
/// the block lies in an active tile (what OpenVDB's leaf-level VolumeHDDA counts as a hit).
/// @details A 64-bit word holds the 4^3 blocks of an aligned 32^3 region, so a ray's
/// neighbouring blocks share a word (and its cache line), and a zero word is an empty region;
/// a word of a second table holds the 4^3 regions of a 128^3 super region, a bit each.
/// Why: a production cache fills about 1% of its box, and with a bit per block in rows the
/// bits of a ray's blocks missed the cache at nearly every step.
/// hits() walks the same leaf-level DDA (math::DDA<Ray, 3>'s steps, as BlockDda takes them) as
/// VolumeRayIntersector inside the regions a region-level DDA finds set (passing over full
/// ones whole), itself inside the super regions a third DDA finds set, and merges runs of set
/// blocks into spans by the same rules, so the spans agree with the intersector's to rounding
/// (it restarts its DDA at every internal node too). A bit test replaces the accessor probes of
/// every level: for rays that all start inside the volume (shadow rays) that is most of the
/// cost of a span walk.
class LeafOccupancy {
public:
    /// Largest bitmap built, in blocks (16 MiB of bits); a box past it is refused.
    static constexpr std::uint64_t kMaxBlocks = std::uint64_t(1) << 27;

    /// The blocks of @a tree inside @a box (index space). valid() is false when the box is
    /// empty or holds more than kMaxBlocks blocks. TreeT: a float tree or a mask tree.
    template <typename TreeT>
    LeafOccupancy(const TreeT& tree, const openvdb::CoordBBox& box);

    bool valid() const { return !mWords.empty(); }
    /// Bytes of the bitmap.
    std::size_t memoryBytes() const { return (mWords.capacity() + mSuper.capacity()) * sizeof(std::uint64_t); }

    /// Whether the block holding index coordinate @a ijk is set; false outside the box.
    bool occupied(const openvdb::Coord& ijk) const
    {
        const std::uint64_t w = wordOf(ijk);
        if (w == kOutside) return false;
        return (mWords[w] >> bitOf(ijk)) & 1u;
    }

    /// Whether the 32^3 region holding index coordinate @a ijk has a set block; false outside.
    bool regionOccupied(const openvdb::Coord& ijk) const
    {
        const std::uint64_t w = wordOf(ijk);
        return w != kOutside && mWords[w] != 0;
    }

    /// Whether the 128^3 region of 4^3 regions holding @a ijk has a set block; false outside.
    bool superRegionOccupied(const openvdb::Coord& ijk) const
    {
        const openvdb::Coord r(ijk.x() >> kLog2Super, ijk.y() >> kLog2Super, ijk.z() >> kLog2Super);
        if (r.x() < mSuperMin.x() || r.y() < mSuperMin.y() || r.z() < mSuperMin.z() || r.x() >= mSuperMax.x() ||
            r.y() >= mSuperMax.y() || r.z() >= mSuperMax.z()) {
            return false;
        }
        return mSuper[superOf(r)] != 0;
    }

    /// @brief The spans of @a ray (already clipped to the box, its times set) through set
    /// blocks, into @a times (cleared first): VolumeRayIntersector::hits' result.
    template <typename RayT, typename ListT>
    void hits(const RayT& ray, ListT& times) const
    {
        using TimeSpan = typename RayT::TimeSpan;
        times.clear();
        TimeSpan t(-1, -1);
        // A run ends where an empty region or an unset block begins.
        auto endRun = [&](double at) {
            if (t.t0 < 0) return;
            t.t1 = at;
            if (t.valid()) times.push_back(t);
            t.set(-1, -1);
        };
        BlockDda<RayT, kLog2Super> super(ray, ray.t0(), ray.t1());
        do {
            if (!superRegionOccupied(super.voxel())) {
                endRun(super.time());
                continue;
            }
            BlockDda<RayT, kLog2Region> region(ray, super.time(), super.next());
            do {
                const std::uint64_t w = wordOf(region.voxel());
                if (w == kOutside || mWords[w] == 0) {
                    endRun(region.time());
                    continue;
                }
                // Why no leaf DDA in a full region: no run ends inside it, and one that starts
                // there starts where the ray enters it (the leaf DDA's first time). Dense
                // volumes (a fog sphere) are mostly such regions.
                if (mWords[w] == ~std::uint64_t(0)) {
                    if (t.t0 < 0) t.t0 = region.time();
                    continue;
                }
                BlockDda<RayT, kLog2Dim> dda(ray, region.time(), region.next());
                do {
                    if (!occupied(dda.voxel())) {
                        endRun(dda.time());
                    } else if (t.t0 < 0) {
                        t.t0 = dda.time();  // the first set block of a run
                    }
                } while (dda.step());
            } while (region.step());
        } while (super.step());
        if (t.t0 >= 0) t.t1 = ray.t1();
        if (t.valid()) times.push_back(t);
    }

    /// @brief Call @a f(k, q, ijk) for every point q = ray(k h) of the lattice k = ceil(t0 / h),
    /// ... while k h <= min(t1, @a tEnd), whose cell ijk (floor of q) lies in a set block, in
    /// order, until @a f returns false. The points of an empty region are passed over a region
    /// at a time. @a ray is clipped to the box and has its times set; @a h > 0, in the ray's
    /// time units; @a tEnd a time past which the caller knows no block is set along the ray.
    template <typename RayT, typename F>
    void forEachOccupiedLatticePoint(const RayT& ray, double h, double tEnd, F&& f) const
    {
        const double t1 = std::min(ray.t1(), tEnd), invH = 1.0 / h;
        for (double k = std::ceil(ray.t0() / h); k * h <= t1; ++k) {
            const openvdb::Vec3d q = ray(k * h);
            const openvdb::Coord ijk = trilinearCell(q);
            if (occupied(ijk)) {
                if (!f(k, q, ijk)) return;
                continue;
            }
            if (regionOccupied(ijk)) continue;
            // Every point before the empty region's exit lies in it (a box is convex), so none
            // of them is set; the slack keeps a point just past the exit from being passed over
            // by the rounding of the exit time.
            const int log2 = superRegionOccupied(ijk) ? kLog2Region : kLog2Super;
            const double next = std::ceil((regionExit(ray, ijk, log2) - kRegionExitSlack) * invH);
            if (next - 1.0 > k) k = next - 1.0;
        }
    }

private:
    static constexpr int kLog2Dim = 3;       ///< a block is a leaf's 8^3 voxels
    static constexpr int kLog2WordDim = 2;   ///< a word is 4^3 blocks
    static constexpr int kWordMask = (1 << kLog2WordDim) - 1;
    static constexpr int kLog2Region = kLog2Dim + kLog2WordDim;  ///< a region (a word) is 32^3 voxels
    static constexpr int kLog2Super = kLog2Region + kLog2WordDim;  ///< a super region (a bit a region) 128^3
    static constexpr std::uint64_t kOutside = ~std::uint64_t(0);
    /// Ray time short of a region's exit (in the ray's units, voxels for an index ray) under
    /// which a lattice point is taken to be inside: far above the rounding of the exit time,
    /// far below any lattice spacing.
    static constexpr double kRegionExitSlack = 1e-3;

    /// The bit, in its region's word, of the block holding index coordinate @a ijk.
    static int bitOf(const openvdb::Coord& ijk)
    {
        return ((ijk.x() >> kLog2Dim) & kWordMask) << (2 * kLog2WordDim) |
               ((ijk.y() >> kLog2Dim) & kWordMask) << kLog2WordDim | ((ijk.z() >> kLog2Dim) & kWordMask);
    }

    /// The region (32^3 voxels) holding index coordinate @a ijk, in regions.
    static openvdb::Coord regionOf(const openvdb::Coord& ijk)
    {
        return openvdb::Coord(ijk.x() >> kLog2Region, ijk.y() >> kLog2Region, ijk.z() >> kLog2Region);
    }

    /// The word of the region holding index coordinate @a ijk, or kOutside.
    std::uint64_t wordOf(const openvdb::Coord& ijk) const
    {
        const openvdb::Coord r = regionOf(ijk);
        if (r.x() < mMin.x() || r.y() < mMin.y() || r.z() < mMin.z() || r.x() >= mMax.x() || r.y() >= mMax.y() ||
            r.z() >= mMax.z()) {
            return kOutside;
        }
        return (std::uint64_t(r.x() - mMin.x()) * std::uint64_t(mDim.y()) + std::uint64_t(r.y() - mMin.y())) *
                   std::uint64_t(mDim.z()) +
               std::uint64_t(r.z() - mMin.z());
    }

    /// The time at which @a ray leaves the aligned cube of 2^@a log2 voxels holding @a ijk
    /// (infinite along no axis).
    template <typename RayT>
    static double regionExit(const RayT& ray, const openvdb::Coord& ijk, int log2)
    {
        const int D = 1 << log2;
        double t = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            const int lo = (ijk[a] >> log2) << log2;
            if (ray.dir()[a] > 0.0) t = std::min(t, (lo + D - ray.eye()[a]) * ray.invDir()[a]);
            if (ray.dir()[a] < 0.0) t = std::min(t, (lo - ray.eye()[a]) * ray.invDir()[a]);
        }
        return t;
    }

    /// Set block @a b (in block coordinates, inside the box).
    void set(const openvdb::Coord& b)
    {
        const openvdb::Coord voxel(b.x() << kLog2Dim, b.y() << kLog2Dim, b.z() << kLog2Dim);
        mWords[wordOf(voxel)] |= std::uint64_t(1) << bitOf(voxel);
    }

    std::uint64_t superOf(const openvdb::Coord& r) const
    {
        return (std::uint64_t(r.x() - mSuperMin.x()) * std::uint64_t(mSuperDim.y()) + std::uint64_t(r.y() - mSuperMin.y())) *
                   std::uint64_t(mSuperDim.z()) +
               std::uint64_t(r.z() - mSuperMin.z());
    }

    openvdb::Coord mMin, mMax, mDim;  ///< in regions; mMax exclusive
    openvdb::Coord mSuperMin, mSuperMax, mSuperDim;  ///< in super regions; mSuperMax exclusive
    std::vector<std::uint64_t> mWords;
    /// A word per super region, a bit per region in it (set where the region has a set block).
    std::vector<std::uint64_t> mSuper;
};

} // namespace zeta
