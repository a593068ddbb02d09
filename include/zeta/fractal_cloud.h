#pragma once
/// @file fractal_cloud.h
/// @brief A generated test volume: a large, sparse cloud of fractal noise carved into a sphere.
///
/// The cloud is a pure function of index space: every voxel's value depends on its index
/// coordinate and the settings only, so the grid is the same for any thread count and any
/// order of work. Where that function is 0 the voxel is inactive background; the generator
/// skips whole 64^3 blocks and 8^3 leaves it can prove empty, so its cost follows the number
/// of active voxels, not the volume of the sphere.

#include "zeta/limits.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <string>

namespace zeta {

/// @brief Settings of a generated cloud. Lengths are in index space (voxels); the sphere is
/// centred on index (0,0,0).
/// @details The noise n is fBm: the sum of @a octaves octaves of value noise, octave i at
/// frequency @a frequency * 2^i with amplitude 2^-i, divided by the sum of the amplitudes so
/// that n lies in [-1, 1]. A voxel at distance r (voxels) from the centre holds
///
///     density * smoothstep((n - threshold) / softness) * smoothstep((radius - r) / (falloff * radius))
///
/// where smoothstep(x) is 3x^2 - 2x^3 on [0, 1], 0 below and 1 above. The cloud is the set of
/// voxels where n > threshold inside the open ball r < radius: its values rise smoothly from 0
/// at its surface to @a density inside. The defaults give about 75 M active voxels (seeds 2
/// to 5: 55 to 85 M) with an active bounding box of more than 2048 voxels on each axis.
struct FractalCloudSettings {
    /// Radius of the sphere the noise is carved into, in voxels; the active bounding box is
    /// at most 2 * radius - 1 voxels on each axis. 1 to kMaxFractalCloudRadius.
    int radius = 1152;
    /// Width of the sphere's falloff as a fraction of @a radius: the value ramps to 0 over the
    /// last falloff * radius voxels inside the radius. In (0, 1].
    double falloff = 0.125;
    /// Octaves of the fBm, 1 to 16; the highest must not exceed 0.5 cycles per voxel.
    int octaves = 4;
    /// Frequency of the lowest octave, in noise cycles (lattice cells) per voxel: its blobs
    /// are about 1 / (2 * frequency) voxels across. > 0.
    double frequency = 1.0 / 256.0;
    /// The normalised noise value the cloud's surface sits at, in [-1, 1): higher is sparser.
    double threshold = 0.54;
    /// Range of normalised noise over which the value rises from 0 to @a density. In (0, 2].
    double softness = 0.1;
    /// Peak value of the density grid (the renderer's units of density). > 0, finite.
    double density = 1.0;
    /// Seed of the noise: the same seed gives the same grid.
    std::uint64_t seed = 1;
    /// World units per voxel (a uniform linear transform, index (0,0,0) at world (0,0,0)). > 0.
    double voxelSize = 1.0;
    /// The velocity written beside the density (a vec3 grid "vel", world units per second,
    /// for motion blur): a uniform drift plus a turn of @a swirl radians per second about the
    /// world y axis through the centre. Both 0: no velocity grid.
    openvdb::Vec3d drift{0.0};
    double swirl = 0.0;
};

/// Largest radius accepted, in voxels: a bounding box of 32768 voxels a side, far beyond what
/// fits in memory at any useful coverage, but well inside OpenVDB's 32-bit coordinates.


/// @brief Throws InputError naming the CLI option (`--radius`, `--octaves`, ...) of the first
/// setting out of range.
void validate(const FractalCloudSettings& s);

/// @brief The settings as one line of `name=value` pairs (stored as grid metadata).
std::string describe(const FractalCloudSettings& s);

/// @brief The value the generated grid holds at index coordinate @a ijk: 0 outside the cloud.
/// @details The generator stores exactly this (as float); slow per call, meant for tests.
float fractalCloudValue(const FractalCloudSettings& s, const openvdb::Coord& ijk);

/// Voxels past the density's leaves that the turning velocity covers: motion blur reads the
/// velocity where the moved density arrives, and a shutter turns it by less than this.
constexpr int kCloudVelocityApron = 32;

/// @brief The velocity of @a s beside @a density: background the drift, and with a swirl,
/// drift + swirl * (z, 0, -x) (world) on every voxel within kCloudVelocityApron of its leaves.
/// Null if both are 0.
openvdb::Vec3SGrid::Ptr makeFractalCloudVelocity(const FractalCloudSettings& s, const openvdb::FloatGrid& density);

/// @brief A FloatGrid named "density" (class GRID_FOG_VOLUME, background 0) holding the cloud:
/// only voxels with value > 0 are active, constant leaves are pruned to tiles. Parallel (TBB),
/// deterministic. Throws InputError for invalid settings.
openvdb::FloatGrid::Ptr makeFractalCloud(const FractalCloudSettings& s);

} // namespace zeta
