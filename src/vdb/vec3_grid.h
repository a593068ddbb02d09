#pragma once
/// @file vec3_grid.h
/// @brief Vec3 grids as zeta reads them: float vec3s (a colour, a velocity needs no double).

#include <openvdb/openvdb.h>

namespace zeta {

/// @brief A float vec3 copy of @a grid (vec3s copied, vec3d converted value for value, tiles
/// kept as tiles, its transform kept), or null if it holds no vec3 values.
openvdb::Vec3SGrid::Ptr floatVec3Copy(const openvdb::GridBase::Ptr& grid);

} // namespace zeta
