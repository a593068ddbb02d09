#pragma once
/// @file test_volumes.h
/// @brief In-memory volumes with known answers, shared by the tests.

#include "support/emission_absorption.h"
#include "vdb/density_volume.h"
#include "zeta/render_job.h"

#include <openvdb/openvdb.h>

#include <string>

namespace zeta::test {

/// openvdb::initialize(), once.
void initOpenVdb();

/// A constant-density box filled as tiles (no leaf nodes where the box is tile-aligned).
/// @param box inclusive index box; voxel size @a voxel.
openvdb::FloatGrid::Ptr tileBox(const openvdb::CoordBBox& box, float density, double voxel = 1.0);

/// A constant-density box written voxel by voxel (leaf nodes only), any alignment.
openvdb::FloatGrid::Ptr voxelBox(const openvdb::CoordBBox& box, float density, double voxel = 1.0);

/// A fog sphere: a narrow-band level set converted with sdfToFogVolume (interior tiles).
openvdb::FloatGrid::Ptr fogSphere(float radius, const openvdb::Vec3f& centre, float voxel = 1.0f);

/// Scattered small blobs of smooth density with empty space between (seeded, deterministic).
openvdb::FloatGrid::Ptr sparseIslands(unsigned seed, int count = 12, int extent = 120);

/// A DensityVolume of @a grid (refusing bad voxels).
DensityVolume volumeOf(openvdb::FloatGrid::Ptr grid, const std::string& label = "test");

/// Settings for a small image, every thread, a camera on +z looking at the volume.
EaSettings smallSettings(int width = 64, int height = 48);

/// A job for the vdb_render model: an image of @a width x @a height, the camera at
/// @a translate (world units) and the model's other defaults.
RenderJob vdbRenderJob(int width, int height, const openvdb::Vec3d& translate);

/// Write @a grids to @a path as a .vdb file.
void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids);

/// Every grid of the .vdb file @a path, read whole; none if there is no such file.
openvdb::GridPtrVec readVdbIfThere(const std::string& path);

/// A fresh empty folder under the system temp folder, named after the running test.
std::string scratchFolder();

} // namespace zeta::test
