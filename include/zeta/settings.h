#pragma once
/// @file settings.h
/// @brief Every setting of a zeta-model render, with the CLI's defaults.

#include "zeta/camera.h"
#include "zeta/image.h"
#include "zeta/options.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief Eulerian motion blur: each primary ray samples the medium at one time t of the shutter,
/// where it was at p - v(p) t, v the velocity grid (world units per second, Houdini's convention).
struct MotionBlur {
    bool enabled = false;
    double open = -0.25, close = 0.25;  ///< the shutter, in frames relative to the frame
    double fps = 24.0;                  ///< frames per second: a shutter time t frames is t / fps seconds
    /// Rays per pixel, their times stratified over the shutter (a hash of the seed and the
    /// pixel places each within its stratum).
    int samples = 16;
};

/// @brief Monte Carlo path tracing (Integrator::Path): its samples and its paths' length.
struct PathTracing {
    int spp = 64;          ///< paths a pixel; with a tolerance, the first pass
    /// Scattering events a path may take: 0 is emission and absorption, 1 single scattering.
    int maxBounces = 64;
    /// > 0: each pixel takes more paths (doubling, up to kMaxPathSamples) until the standard
    /// error of its RGB mean is at most this in every channel.
    double tolerance = 0.0;
};

struct RenderSettings {
    int width = 640, height = 480;
    CameraSettings camera;
    SamplerKind sampler = SamplerKind::Trilinear;
    Quadrature quadrature = Quadrature::Riemann;
    ZetaMode zeta = ZetaMode::Table;
    int tableSize = 4096;              ///< intervals of the 1 - zeta table
    double stepVoxels = 0.5;           ///< step, in units of the grid's shortest voxel edge
    double offset = 0.5;               ///< where in each step the sample sits, in [0, 1)
    bool jitter = false;               ///< draw the offset per pixel from a seeded hash
    std::uint64_t seed = 0;            ///< seed of the jitter hash
    openvdb::Vec3d background{0.0};    ///< I0 behind the volume (RGB)
    double minTransmittance = 1e-6;    ///< early termination; 0 disables
    ShadowMode shadows = ShadowMode::Exact;
    double shadowStepVoxels = 1.0;     ///< shadow-ray step, in units of the shortest voxel edge
    std::vector<std::string> aovs;     ///< layers to compute beside RGBA (aov.h)
    bool dense = false;                ///< integrate through a dense copy, without the tree
    int threads = 0;                   ///< 0: all cores
    SimdMode simd = SimdMode::Auto;    ///< the inner loops' instructions (refused if the CPU lacks them)
    /// Also render a deep image (RenderResult::deep): per pixel at most deepSamples samples
    /// front to back, each of about an equal share of the pixel's opacity.
    bool deep = false;
    int deepSamples = 32;
    /// Motion blur from the velocity grid (VolumeBinding::velocity).
    MotionBlur motion;
    Integrator integrator = Integrator::March;
    PathTracing path;  ///< Integrator::Path
    /// Render only these pixels of the width x height image (a farm tile); the image holds
    /// them with its window set, and each is bit-identical to the whole render's.
    std::optional<PixelRect> crop;
};

/// @brief Throws InputError naming the first option with an impossible value.
void validate(const RenderSettings& settings);

} // namespace zeta
