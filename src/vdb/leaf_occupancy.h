#pragma once
/// @file leaf_occupancy.h
/// @brief Which 8^3 blocks of a tree hold a leaf or lie in an active tile, as a bitmap, and
/// the leaf-level spans of a ray through them: VolumeRayIntersector::hits without the tree.

#include <openvdb/math/DDA.h>
#include <openvdb/openvdb.h>

#include <cstdint>
#include <vector>

namespace zeta {

/// @brief A bit per 8^3 block of an index box: set where the tree has a leaf node there or
/// the block lies in an active tile (what OpenVDB's leaf-level VolumeHDDA counts as a hit).
/// @details hits() walks the same leaf-level DDA (math::DDA<Ray, 3>) as VolumeRayIntersector
/// over the whole ray at once and merges runs of set blocks into spans by the same rules, so
/// the spans agree with the intersector's to rounding (it restarts its DDA at every internal
/// node). A bit test replaces the accessor probes of every level: for rays that all start
/// inside the volume (shadow rays) that is most of the cost of a span walk.
class LeafOccupancy {
public:
    /// Largest bitmap built, in blocks (16 MiB of bits); a box past it is refused.
    static constexpr std::uint64_t kMaxBlocks = std::uint64_t(1) << 27;

    /// The blocks of @a tree inside @a box (index space). valid() is false when the box is
    /// empty or holds more than kMaxBlocks blocks. TreeT: a float tree or a mask tree.
    template <typename TreeT>
    LeafOccupancy(const TreeT& tree, const openvdb::CoordBBox& box);

    bool valid() const { return !mBits.empty(); }
    /// Bytes of the bitmap.
    std::size_t memoryBytes() const { return mBits.capacity() * sizeof(std::uint64_t); }

    /// Whether the block holding index coordinate @a ijk is set; false outside the box.
    bool occupied(const openvdb::Coord& ijk) const
    {
        const openvdb::Coord b(ijk.x() >> kLog2Dim, ijk.y() >> kLog2Dim, ijk.z() >> kLog2Dim);
        if (b.x() < mMin.x() || b.y() < mMin.y() || b.z() < mMin.z() || b.x() >= mMax.x() || b.y() >= mMax.y() ||
            b.z() >= mMax.z()) {
            return false;
        }
        const std::uint64_t i = bitOf(b);
        return (mBits[i >> 6] >> (i & 63)) & 1u;
    }

    /// @brief The spans of @a ray (already clipped to the box, its times set) through set
    /// blocks, into @a times (cleared first): VolumeRayIntersector::hits' result.
    template <typename RayT, typename ListT>
    void hits(const RayT& ray, ListT& times) const
    {
        using TimeSpan = typename RayT::TimeSpan;
        times.clear();
        openvdb::math::DDA<RayT, kLog2Dim> dda(ray);
        TimeSpan t(-1, -1);
        do {
            if (occupied(dda.voxel())) {
                if (t.t0 < 0) t.t0 = dda.time();  // the first set block of a run
            } else if (t.t0 >= 0) {
                t.t1 = dda.time();  // the run ends where an unset block begins
                if (t.valid()) times.push_back(t);
                t.set(-1, -1);
            }
        } while (dda.step());
        if (t.t0 >= 0) t.t1 = dda.maxTime();
        if (t.valid()) times.push_back(t);
    }

private:
    static constexpr int kLog2Dim = 3;

    std::uint64_t bitOf(const openvdb::Coord& b) const
    {
        return (std::uint64_t(b.x() - mMin.x()) * std::uint64_t(mDim.y()) + std::uint64_t(b.y() - mMin.y())) *
                   std::uint64_t(mDim.z()) +
               std::uint64_t(b.z() - mMin.z());
    }
    void set(const openvdb::Coord& b)
    {
        const std::uint64_t i = bitOf(b);
        mBits[i >> 6] |= std::uint64_t(1) << (i & 63);
    }

    openvdb::Coord mMin, mMax, mDim;  ///< in blocks; mMax exclusive
    std::vector<std::uint64_t> mBits;
};

} // namespace zeta
