#pragma once
/// @file kernel_context.h
/// @brief What every kernel reads (KernelContext, built by render()) and the per-pixel camera
/// ray and lattice it marches, with the hashes that place jittered samples and shutter times.

#include "core/ray_box.h"
#include "core/majorants.h"
#include "integrate/optical_table.h"
#include "integrate/ray_aovs.h"
#include "integrate/ray_march.h"
#include "integrate/scene_medium.h"
#include "integrate/shadow_march.h"
#include "render/shadow_lookup.h"
#include "simd/brick_run.h"
#include "simd/emission_run.h"
#include "vdb/dense_grid.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "zeta/camera.h"
#include "zeta/control.h"
#include "zeta/deep_image.h"
#include "zeta/image.h"
#include "zeta/limits.h"
#include "zeta/settings.h"
#include "zeta/stats.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace zeta {

/// @brief Everything the per-pixel work reads, shared by all threads; built by render().
struct KernelContext {
    // Image and camera.
    Camera camera;
    openvdb::Vec3d I0{0.0};              ///< background radiance behind the volume
    double clipNear = 0.0;               ///< world distances along the view axis: the march
    double clipFar = std::numeric_limits<double>::infinity();  ///< covers [clipNear, clipFar] only
    double offset = 0.5;                 ///< lattice offset within a step, when not jittered
    bool jitter = false;                 ///< draw the offset per pixel instead
    std::uint64_t seed = 0;              ///< of the jitter
    // Volume, index space.
    const openvdb::math::MapBase* map = nullptr;  ///< index <-> world of the density grid
    openvdb::BBoxd box;                  ///< support box
    const openvdb::FloatGrid* field = nullptr;    ///< emission or temperature grid
    bool fieldIsDensity = false;         ///< field is the density grid: its bricks and copy are the density's
    /// The field is the density and emits linearly in it: j = emissionPerDensity * density.
    bool densityEmitsLinearly = false;
    openvdb::Vec3d emissionPerDensity{0.0};
    const openvdb::Vec3SGrid* color = nullptr;    ///< colour grid
    const LeafBricks* densityBricks = nullptr;    ///< sparse path: the density's stencils
    const LeafBricks* fieldBricks = nullptr;      ///< sparse path: the field's
    SamplerKind sampler = SamplerKind::Trilinear;
    const SpanTopology* topology = nullptr;       ///< sparse path
    const DenseGrid* denseDensity = nullptr;      ///< dense path
    const DenseGrid* denseField = nullptr;
    bool wholeRays = false;              ///< sparse path, but gaps are not homogeneous: walk every sample
    SimdMode simd = SimdMode::Off;       ///< the SIMD form the CPU runs (resolved: never Auto)
    SumBrickRun sumBrickRun = nullptr;   ///< its sum over a brick's run of samples; null: scalar
    MarchEmissionRun marchEmissionRun = nullptr;  ///< its product/sum of an emitting run; null: scalar
    // Numerics.
    double dt = 0.0;                     ///< world step
    double minTransmittance = 1e-6;
    TableZeta zeta = TableZeta::exact();
    // Medium.
    openvdb::Vec3d sigmaPerValue{0.0};   ///< sigma_t per unit density (density scale applied)
    double backgroundDensity = 0.0;
    openvdb::Vec3d backgroundEmission{0.0};              ///< j between the field's nodes
    const ValueTable<double>* tfSigma = nullptr;             ///< transfer function: density -> sigma_t
    const ValueTable<openvdb::Vec3d>* emission = nullptr;    ///< field or density -> j
    ConstantTerms constant;
    // Lights.
    std::vector<IndexLight> lights;
    openvdb::Vec3d albedo{0.0};
    double anisotropy = 0.0;
    double shadowDt = 0.0;               ///< world step of shadow rays
    double shadowStopDepth = 0.0;        ///< density integral past which a light is blocked
    /// Per tabulated light (IndexLight::cache): its voxels' D (cache mode) or its map (map mode).
    std::vector<LazyVoxelCache*> shadowCaches;
    std::vector<const ShadowMap*> shadowMaps;
    // Outputs.
    Image* image = nullptr;
    bool aovPerLight = false;            ///< one scatter layer per light
    /// The deep image, if one is asked for (the kernels with AOVs record steps): its samples,
    /// at most deepSamples a pixel, and its layers.
    DeepImage* deep = nullptr;
    int deepSamples = 0;
    RayAovs::DeepLayers deepLayers;
    // Motion blur (the kernels with AOVs): a moving medium, null if static.
    const openvdb::Vec3SGrid* velocity = nullptr;
    double motionReach = 0.0;  ///< voxels the moving medium's samples read away from where they are
    openvdb::Mat3d velocityToIndex = openvdb::Mat3d::identity();  ///< index image of a world velocity
    double shutterOpen = 0.0, shutterClose = 0.0;  ///< frames from the frame
    double fps = 24.0;
    int motionSamples = 1;                         ///< rays per pixel, one time each
    // Path tracing (--integrator path).
    PathTracing path;
    MajorantView majorants;  ///< rates bounding the extinction, per cube of the density grid
    openvdb::Mat3d worldToIndex = openvdb::Mat3d::identity();  ///< index image of a world vector
    openvdb::Mat3d indexToWorld = openvdb::Mat3d::identity();  ///< world image of an index vector
    float* layer(const char* name) const;
    const RenderControl* control = nullptr;  ///< progress per tile; a raised token skips the rest
};

namespace detail {

/// splitmix64's finalizer: a well-mixed 64-bit hash of a 64-bit key.
inline std::uint64_t
mix64(std::uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// The jittered lattice offset of pixel (i, j), uniform in [0, 1): a pure function of the
/// seed and the pixel, so images stay bit-identical for any thread count.
inline double
jitterOffset(std::uint64_t seed, int i, int j)
{
    const std::uint64_t key = (std::uint64_t(std::uint32_t(j)) << 32) | std::uint32_t(i);
    return double(mix64(mix64(seed) ^ key) >> 11) * 0x1.0p-53;
}

/// Where in its stratum of the shutter ray @a k of pixel (i, j) takes its time, uniform in
/// [0, 1): as jitterOffset, a stream of its own (the salt keeps it apart from the lattice's).
inline double
shutterJitter(std::uint64_t seed, int i, int j, int k)
{
    constexpr std::uint64_t kShutterSalt = 0x6d6f74696f6e626cull;  // "motionbl"
    const std::uint64_t key = (std::uint64_t(std::uint32_t(j)) << 32) | std::uint32_t(i);
    return double(mix64(mix64(mix64(seed ^ kShutterSalt) ^ key) + std::uint64_t(k)) >> 11) * 0x1.0p-53;
}

/// @brief Pixel (i, j)'s camera ray: in world space, and in index space clipped to the
/// support box as the lattice the march walks (none if it misses the box).
struct PixelRay {
    WorldRay world;
    std::optional<RayLattice> lattice;
    double eyeDistance = 0.0;  ///< world distance from the eye to the lattice's t = 0
    bool capped = false;       ///< its march was cut at kMaxRaySamples steps
};

inline PixelRay
pixelRay(const KernelContext& c, int i, int j)
{
    PixelRay p{c.camera.ray(i, j), std::nullopt, 0.0};
    const openvdb::Vec3d o = c.map->applyInverseMap(p.world.origin);
    const openvdb::Vec3d d = c.map->applyInverseJacobian(p.world.dir);
    double t0, t1;
    bool hit = clipToBox(o, d, c.box, t0, t1);
    if (hit) {
        // The clip planes in ray distance (the ray's cosine with the view axis is > 0). Why
        // the far plane shortens the lattice and the near one moves it: samples in front of
        // the far plane stay where the unclipped render takes them, and its last step is cut
        // at the plane with its exact zeta; a lattice cannot start mid-step.
        const double cosView = p.world.dir.dot(c.camera.forward());
        t0 = std::max(t0, c.clipNear / cosView);
        t1 = std::min(t1, c.clipFar / cosView);
        hit = t0 <= t1;
    }
    if (hit) {
        const double offset = c.jitter ? jitterOffset(c.seed, i, j) : c.offset;
        p.lattice = RayLattice{o + d * t0, d, t1 - t0, c.dt, offset};
        p.eyeDistance = t0;
        // A march past the per-ray cap stops there; --stats counts such rays.
        if (p.lattice->length > double(kMaxRaySamples) * c.dt) {
            p.lattice->length = double(kMaxRaySamples) * c.dt;
            p.capped = true;
        }
    }
    return p;
}

/// Adds what a ray that entered the box did to the stats.
template <typename ResultT>
void
countRay(RenderStats& s, const RayLattice& ray, const ResultT& r)
{
    ++s.raysHit;
    s.samples += r.samples;
    s.spans += r.spans;
    s.terminated += r.terminated ? 1 : 0;
    s.boxLength += ray.length;
    s.spanLength += r.spanLength;
}

/// Where a kernel writes its AOVs: one pointer per layer, null when not asked for.
struct AovLayers {
    float *T[3] = {}, *emission[3] = {}, *scatter[3] = {}, *depth = nullptr, *depthMean = nullptr,
          *samples = nullptr;
    std::vector<float*> perLight;  ///< 3 per light

    explicit AovLayers(const KernelContext& c);
};

} // namespace detail

} // namespace zeta
