#pragma once
/// @file vdb_render.h
/// @brief The settings of `--model vdb_render`: OpenVDB vdb_render's fog-volume model and
/// camera, its option names and defaults, every time and step in index units (voxels).
/// What the model computes, and where it differs from vdb_render, is documented in
/// src/vdb_render/vdb_render_model.h.

#include "zeta/image.h"
#include "zeta/options.h"

#include <openvdb/openvdb.h>

#include <limits>
#include <optional>

namespace zeta {

/// Every vdb_render option that changes a fog-volume image, with vdb_render's defaults.
struct VdbRenderSettings {
    /// σa per channel, per unit density per voxel (index length), not per world unit.
    openvdb::Vec3d absorb{0.1};
    /// σs per channel, per unit density per voxel.
    openvdb::Vec3d scatter{1.5};
    /// World direction toward the directional light; any non-zero length (normalised).
    openvdb::Vec3d lightDir{0.3, 0.3, 0.0};
    openvdb::Vec3d lightColor{0.7};
    /// Shadow optical depth is divided by 1 + gain·t, t the shadow-ray distance in voxels
    /// (vdb_render's stand-in for multiple scattering; 0 = single scattering).
    double gain = 0.2;
    /// Densities below it are skipped; rays stop when the squared RGB norm of T is below it.
    double cutoff = 0.005;
    double step = 1.0;        ///< primary-ray step, voxels
    double shadowStep = 3.0;  ///< shadow-ray step, voxels
    /// @brief Shadows from a cache instead of a shadow ray per sample (not vdb_render's).
    /// @details The cache holds the shadow-ray depth at the nodes of a lattice shadowCacheSpacing
    /// voxels apart, each computed by vdb_render's own shadow march from the node the first
    /// time a sample needs it; a sample blends its cell's eight. Exact at the nodes,
    /// interpolated between them.
    bool shadowCache = false;
    /// Node spacing of the shadow cache in voxels: 1, 2, 4 or 8. A 2-voxel lattice casts
    /// about 8x fewer shadow rays than one node per voxel, and blends over twice the
    /// distance (on smoke1 at 640x480: RMSE 4.7e-3 against exact shadows, 1.2e-3 at 1).
    int shadowCacheSpacing = 1;

    VdbRenderCamera camera = VdbRenderCamera::Perspective;
    openvdb::Vec3d translate{0.0};         ///< eye, world units, applied after the rotation
    std::optional<openvdb::Vec3d> rotate;  ///< degrees about X, then Y, then Z
    /// World point to aim at; with neither it nor rotate, the active voxels' bbox centre.
    std::optional<openvdb::Vec3d> lookat;
    openvdb::Vec3d up{0.0, 1.0, 0.0};  ///< world up for the aim
    double focal = 50.0;               ///< perspective focal length, mm
    /// Perspective horizontal field of view, degrees; when set it replaces focal.
    std::optional<double> fov;
    double aperture = 41.2136;  ///< perspective frame width, mm
    double frame = 1.0;         ///< orthographic frame width, world units
    double nearPlane = 1e-3;    ///< planar depth, world units
    double farPlane = std::numeric_limits<float>::max();  ///< planar depth, world units
    int width = 1920, height = 1080;
    int threads = 0;  ///< worker threads; 0 = all cores
    /// The shadow rays' instructions (RenderSettings::simd): Auto takes the widest the CPU
    /// has; every form gives the scalar image.
    SimdMode simd = SimdMode::Auto;
    /// Render only these pixels (a farm tile); see RenderSettings::crop.
    std::optional<PixelRect> crop;
};

/// @brief Refuse impossible values: InputError naming the option (--absorb, --step, ...).
void validate(const VdbRenderSettings& s);

} // namespace zeta
