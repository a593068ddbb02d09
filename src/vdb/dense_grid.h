#pragma once
/// @file dense_grid.h
/// @brief A dense copy of a box of a grid: the reference the sparse path is checked against.

#include <openvdb/openvdb.h>

#include <cstddef>
#include <vector>

namespace zeta {

/// @brief Every value of @a grid inside an index box, in a flat array (x fastest).
/// @details Outside the box it answers the grid's background, so a sampler reading
/// a stencil that pokes past the box sees what the tree would give there.
class DenseGrid {
public:
    /// Largest dense copy zeta makes, in voxels (4 GiB of floats).
    static constexpr std::size_t kMaxVoxels = std::size_t(1) << 30;

    /// @throw InputError if the box holds more than kMaxVoxels voxels.
    DenseGrid(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box);

    const openvdb::CoordBBox& box() const { return mBox; }
    std::size_t voxelCount() const { return mValues.size(); }

    float value(const openvdb::Coord& ijk) const
    {
        if (!mBox.isInside(ijk)) return mBackground;
        const openvdb::Coord d = ijk - mBox.min();
        return mValues[(std::size_t(d.z()) * mDim.y() + d.y()) * mDim.x() + d.x()];
    }

private:
    openvdb::CoordBBox mBox;
    openvdb::Coord mDim;
    float mBackground;
    std::vector<float> mValues;
};

/// @brief The voxel-source view of a DenseGrid that samplers take (a cheap handle).
class DenseVoxels {
public:
    explicit DenseVoxels(const DenseGrid& grid) : mGrid(&grid) {}
    float value(const openvdb::Coord& ijk) const { return mGrid->value(ijk); }

private:
    const DenseGrid* mGrid;
};

} // namespace zeta
