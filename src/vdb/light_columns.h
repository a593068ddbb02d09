#pragma once
/// @file light_columns.h
/// @brief How far toward a directional light a grid's leaves and active tiles reach, per
/// column along the light: where a shadow ray leaves the last of them.

#include "core/convention.h"
#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace zeta {

/// @brief The grid's 8^3 blocks (leaves, and the blocks of active tiles) projected along one
/// direction onto a plane of square columns; per column, the farthest any of them reaches
/// along the direction.
/// @details A ray along the direction from a point p stays in p's column, and every block it
/// meets projects onto p's column, so past exitTime(p) it meets none: shadow rays toward a
/// directional light end there instead of at the bounding box, which in a production cache
/// (a cloud filling 1% of its box) is most of their length. Conservative: each block is
/// entered in every column its projected corners' rectangle covers.
class LightColumns {
public:
    /// Side of a column, in voxels (index units).
    static constexpr double kColumnSide = 8.0, kInvColumnSide = 1.0 / kColumnSide;
    /// Ray time added to every exit, and width added around every block's projection (index
    /// units): far above the rounding of a dot product of index coordinates, far below a voxel.
    static constexpr double kExitSlack = 1e-3;
    /// Most columns made; a projection needing more makes none (valid() is false).
    static constexpr std::uint64_t kMaxColumns = std::uint64_t(1) << 24;

    /// Columns along @a dir (index space; any length but 0) over the leaves and active tiles
    /// of @a tree. TreeT: a float tree or a mask tree.
    template <typename TreeT>
    LightColumns(const TreeT& tree, const openvdb::Vec3d& dir);

    bool valid() const { return !mReach.empty(); }
    /// Bytes of the table.
    std::size_t memoryBytes() const { return mReach.capacity() * sizeof(float); }

    /// @brief The time t (index units along the unit direction) past which the ray p + t·dir
    /// meets no block of the tree: negative where p's column holds none. Only for valid().
    ZETA_HOT_INLINE double exitTime(const openvdb::Vec3d& p) const
    {
        const int i = floorToInt((p.dot(mU) - mU0) * kInvColumnSide), j = floorToInt((p.dot(mV) - mV0) * kInvColumnSide);
        if (i < 0 || j < 0 || i >= mNu || j >= mNv) return -1.0;  // outside every block's shadow
        const float reach = mReach[std::size_t(i) * std::size_t(mNv) + std::size_t(j)];
        if (reach == std::numeric_limits<float>::lowest()) return -1.0;
        return double(reach) - p.dot(mDir) + kExitSlack;
    }

private:
    /// A box's projection: its rectangle in (u, v) and its reach, the largest dir·x.
    struct Footprint {
        double u0, v0, u1, v1, reach;
    };
    Footprint footprint(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) const;
    /// Enter the index box [lo, hi] (continuous) in the columns it covers.
    void add(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi);

    openvdb::Vec3d mDir, mU, mV;  ///< the unit direction and two unit axes across it
    double mU0 = 0.0, mV0 = 0.0;  ///< the plane's corner, in (u, v)
    int mNu = 0, mNv = 0;         ///< columns along u and v
    /// Per column (u major), the largest dir·x over its blocks; lowest() where none.
    std::vector<float> mReach;
};

} // namespace zeta
