#pragma once
/// @file density_volume.h
/// @brief A scalar density grid loaded, validated and ready to render.

#include "vdb/voxel_validation.h"

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

namespace zeta {

/// @brief The world-space box around an inclusive index box of voxel centres (its eight
/// corners through @a transform). Empty for an empty box.
openvdb::BBoxd worldBoxOf(const openvdb::CoordBBox& voxels, const openvdb::math::Transform& transform);

/// @brief One scalar grid chosen from a file (or handed over in memory), converted to
/// float and checked for voxels a fog volume cannot hold.
/// @details All boxes are in the grid's index space; the transform maps index to world.
/// The grid is shared, never copied: a DensityVolume is cheap to pass around.
class DensityVolume {
public:
    /// @brief Load a grid from a .vdb file.
    /// @param path the .vdb file.
    /// @param selector "" (the grid named "density", else the first scalar grid),
    ///        "NAME" (the first grid of that name) or "NAME[K]" (its K-th, from 0).
    /// @param policy what to do with NaN, infinite or negative voxels.
    /// @throw InputError naming the file and grid for any problem.
    /// @param levelSetToFog convert a level-set grid to fog (openvdb::tools::sdfToFogVolume:
    ///        1 inside, a linear ramp across the narrow band, 0 outside) instead of refusing it.
    static DensityVolume load(const std::string& path, const std::string& selector,
                              BadVoxelPolicy policy, bool levelSetToFog = false);

    /// @brief Wrap a grid already in memory. Double grids are converted to float.
    /// @throw InputError if the grid is not scalar, is a frustum, or holds bad voxels.
    static DensityVolume fromGrid(openvdb::GridBase::Ptr grid, const std::string& label,
                                  BadVoxelPolicy policy, bool levelSetToFog = false);

    /// @brief Post-multiply the grid's index-to-world transform by the affine @a m (OpenVDB's
    /// row-vector convention: world = index * transform * m). The transform is copied first,
    /// so grids sharing it are untouched.
    /// @throw InputError if the result is singular.
    void applyWorldTransform(const openvdb::Mat4d& m);

    const openvdb::FloatGrid& grid() const { return *mGrid; }
    openvdb::FloatGrid::ConstPtr gridPtr() const { return mGrid; }
    /// "file.vdb:name" or the label given to fromGrid; used in messages and metadata.
    const std::string& label() const { return mLabel; }
    std::string gridName() const { return mGrid->getName(); }

    /// Inclusive index bounding box of voxels and tiles that carry a value: active ones
    /// and inactive ones whose value differs from the background. Empty if none.
    const openvdb::CoordBBox& valueVoxels() const { return mValueVoxels; }
    /// World-space box around the value-carrying voxels (their corners transformed).
    openvdb::BBoxd worldBounds() const;

    /// Smallest and largest value anywhere in the grid, background included.
    float minValue() const { return mMinValue; }
    float maxValue() const { return mMaxValue; }
    /// The shortest edge of a voxel, in world units (steps are multiples of it).
    double minVoxelSize() const;
    /// What validation found (and, with the sanitize policy, replaced by zero).
    const BadVoxelReport& badVoxels() const { return mBadVoxels; }
    /// Whether a level-set conversion was asked for a grid that is not a level set (and so
    /// left as it is).
    bool notLevelSet() const { return mNotLevelSet; }

private:
    DensityVolume() = default;
    void prepare(BadVoxelPolicy policy);

    openvdb::FloatGrid::Ptr mGrid;
    std::string mLabel;
    openvdb::CoordBBox mValueVoxels;
    float mMinValue = 0.0f, mMaxValue = 0.0f;
    BadVoxelReport mBadVoxels;
    bool mNotLevelSet = false;
};

/// @brief Adds to @a warnings what loading @a volume did that its options did not say: the
/// voxels --sanitize replaced ("file.vdb:density: 3 NaN voxels, e.g. at [1,2,3] rendered as 0
/// (--sanitize)"), a --from-level-set that found no level set; @a verb says what became of them.
void noteLoading(const DensityVolume& volume, std::vector<std::string>& warnings, const char* verb = "rendered");

} // namespace zeta
