#pragma once
/// @file voxel_validation.h
/// @brief Finding (and optionally zeroing) voxels a fog volume cannot hold.

#include <openvdb/openvdb.h>

#include <cstdint>
#include <string>
#include <vector>

namespace zeta {

/// What to do with NaN, infinite or negative values.
enum class BadVoxelPolicy {
    Refuse,   ///< throw InputError naming how many and where (the default)
    Sanitize  ///< replace them by zero and report the count
};

/// @brief Counts of bad values, in voxels (an active or inactive tile counts its volume).
struct BadVoxelReport {
    std::uint64_t nan = 0, infinite = 0, negative = 0;
    bool badBackground = false;
    /// Index coordinates of the first few bad voxels found, for the message.
    std::vector<openvdb::Coord> examples;

    std::uint64_t total() const { return nan + infinite + negative; }
    /// "3 NaN, 1 negative voxels, e.g. at [1,2,3] [4,5,6]"
    std::string describe() const;
};

/// @brief Scan every value of @a grid (voxels, tiles and background).
/// @details With BadVoxelPolicy::Sanitize the bad values are set to zero in place.
BadVoxelReport validateVoxels(openvdb::FloatGrid& grid, BadVoxelPolicy policy);

/// @brief What a scalar grid holds, found in one pass over every stored value.
struct GridValues {
    /// Smallest and largest value anywhere in the grid, background included.
    float minValue = 0.0f, maxValue = 0.0f;
    /// Inclusive index box of the voxels and tiles that carry a value: active ones and
    /// inactive ones whose value differs from the background. Empty if none.
    openvdb::CoordBBox valueVoxels;
    /// The NaN, infinite and negative values, as validateVoxels(grid, Refuse) counts them.
    BadVoxelReport bad;
};

/// @brief Scan every value of @a grid (leaf voxels, tiles of every level, the background)
/// on all threads: the leaves and the internal nodes are visited in parallel.
/// @details The counts and the range do not depend on the number of threads, nor do the
/// example positions (the first bad values in leaf order, then in tile order).
GridValues scanValues(const openvdb::FloatGrid& grid);

} // namespace zeta
