#pragma once
/// @file velocity_field.h
/// @brief The velocity grid a motion-blurred render reads: found in a .vdb file by Houdini's
/// names (a vec3 grid `vel` or `v`, or three float grids `vel.x vel.y vel.z` or `v.x v.y v.z`)
/// or given in memory, as float vec3s in world units per second, in the density's index space.

#include "vdb/density_volume.h"

#include <openvdb/openvdb.h>

#include <string>

namespace zeta {

/// @brief The velocity grid of @a file: @a selector names a vec3 grid or the stem NAME of
/// three float grids NAME.x NAME.y NAME.z; "" finds the default names.
/// @throw InputError naming the file and grid when none is found, when it holds other values,
/// when its transform differs from @a density's, or for a non-finite velocity.
openvdb::Vec3SGrid::Ptr loadVelocityGrid(const std::string& file, const std::string& selector,
                                          const DensityVolume& density);

/// @brief @a grid (vec3 float or double) as the velocity of @a density, checked as loadVelocityGrid.
openvdb::Vec3SGrid::Ptr velocityGridOf(const openvdb::GridBase::Ptr& grid, const std::string& label,
                                        const DensityVolume& density);

/// The largest speed the grid holds (its background included), world units per second.
double maxSpeed(const openvdb::Vec3SGrid& velocity);

} // namespace zeta
