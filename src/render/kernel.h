#pragma once
/// @file kernel.h
/// @brief The per-pixel work of a render, specialized at compile time for one effect set.
///
/// render() (renderer.cpp) resolves the scene into a KernelContext and picks one
/// Kernel<...>::run; the kernels are instantiated in kernels_*.cpp, a file per family, so
/// they compile in parallel. Each one walks every pixel in parallel over image tiles with a
/// per-thread worker that owns its accessors, span walkers and AOV accumulators.

#include "core/ray_box.h"
#include "integrate/optical_table.h"
#include "integrate/ray_march.h"
#include "integrate/scene_medium.h"
#include "integrate/shadow_march.h"
#include "render/deep_pixel.h"
#include "render/pixel_loop.h"
#include "render/render_budget.h"
#include "render/shadow_lookup.h"
#include "simd/brick_run.h"
#include "simd/emission_run.h"
#include "vdb/dense_grid.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "vdb/span_walker.h"
#include "zeta/camera.h"
#include "zeta/control.h"
#include "zeta/image.h"
#include "zeta/stats.h"

#include <openvdb/openvdb.h>
#include <tbb/enumerable_thread_specific.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace zeta {

/// Which emission term a kernel computes.
enum class EmissionKind { None, Field, Density };
/// Which lights a kernel computes: none, or single scattering from every light, each through
/// its shadow ray or (a directional light in cache or map mode, IndexLight::cache) its shadow
/// cache or map.
enum class LightKind { None, SingleScattering };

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

/// @brief The voxel source and span walker of the sparse path (the tree's bricks, the span
/// topology) or of the dense path (the dense copy, one span a ray).
template <bool Dense>
struct VoxelPath {
    using Voxels = std::conditional_t<Dense, DenseVoxels, BrickVoxels>;
    using Walker = std::conditional_t<Dense, DenseSpans, SpanWalker>;

    static Voxels voxels(const LeafBricks* bricks, const DenseGrid* dense)
    {
        if constexpr (Dense) {
            return DenseVoxels(*dense);
        } else {
            return BrickVoxels(*bricks);
        }
    }
    static Walker walker(const KernelContext& c)
    {
        if constexpr (Dense) {
            return DenseSpans();
        } else {
            return SpanWalker(*c.topology);
        }
    }
};

/// The extinction term of a kernel, from the context's per-value sigma (or transfer table).
template <typename ExtinctionT>
ExtinctionT
extinctionOf(const KernelContext& c)
{
    ExtinctionT extinction{};
    if constexpr (std::is_same_v<ExtinctionT, TabulatedExtinction>) {
        extinction.sigma = c.tfSigma;
    } else if constexpr (std::is_same_v<typename ExtinctionT::Spectrum, double>) {
        extinction.sigmaPerValue = c.sigmaPerValue[0];
    } else {
        extinction.sigmaPerValue = c.sigmaPerValue;
    }
    return extinction;
}

/// Writes pixel @a pixel's AOVs from what its ray accumulated.
template <typename AovT, typename ResultT>
void
writeAovs(const AovLayers& layers, std::size_t pixel, const openvdb::Vec3d& T, const AovT& aov, const ResultT& r)
{
    for (int ch = 0; ch < 3; ++ch) {
        if (layers.T[ch]) layers.T[ch][pixel] = float(T[ch]);
        if (layers.emission[ch]) layers.emission[ch][pixel] = float(aov.emission[ch]);
        if (layers.scatter[ch]) layers.scatter[ch][pixel] = float(aov.scatter[ch]);
        for (std::size_t l = 0; l < layers.perLight.size() / 3; ++l) {
            layers.perLight[3 * l + ch][pixel] = float(aov.scatterPerLight[l][ch]);
        }
    }
    if (layers.depth) layers.depth[pixel] = float(aov.halfOpacityDistance);
    if (layers.depthMean) layers.depthMean[pixel] = float(aov.meanDistance());
    if (layers.samples) layers.samples[pixel] = float(r.samples);
}

/// @brief Pixel (i, j) through worker @a w (its medium, span walker and AOVs): the ray's
/// march, the pixel's RGBA and AOVs, and what it did added to @a s.
template <typename RuleT, typename Spectrum, bool Aovs, typename WorkerT>
void
tracePixel(const KernelContext& c, WorkerT& w, const AovLayers& layers, int i, int j, RenderStats& s)
{
    const PixelRay pr = pixelRay(c, i, j);
    ++s.rays;
    BasicRayResult<Spectrum> r;
    if (pr.lattice) {
        const RayLattice& ray = *pr.lattice;
        if constexpr (Aovs) w.aov.reset(pr.eyeDistance, pr.world.dir.dot(c.camera.forward()));
        w.medium.beginRay(pr.world.dir);
        if (w.spans && !c.wholeRays) {
            w.spans->start(ray.entry, ray.dir, ray.length);
            r = integrateRay<RuleT>(ray, *w.spans, w.medium, c.zeta, c.minTransmittance, w.aov);
        } else {
            r = integrateRay<RuleT>(ray, WholeRay(ray.length), w.medium, c.zeta, c.minTransmittance, w.aov);
        }
        countRay(s, ray, r);
        s.cappedRays += pr.capped ? 1 : 0;
    } else if constexpr (Aovs) {
        w.aov.reset(0.0);
    }
    const openvdb::Vec3d T = toRgb(r.T);
    const openvdb::Vec3d rgb = r.C + c.I0 * T;
    float* px = c.image->pixel(i, j);
    px[0] = float(rgb[0]), px[1] = float(rgb[1]), px[2] = float(rgb[2]);
    px[3] = float(meanChannel(r.alpha));
    if constexpr (Aovs) {
        writeAovs(layers, c.image->indexOf(i, j), T, w.aov, r);
        if (c.deep) mergeDeepSteps(w.aov.steps, c.deepSamples, c.deep->at(i, j), c.deep->layersAt(i, j));
    }
}


} // namespace detail

/// @brief One kernel: the rule, the extinction, emission and lights it computes, whether a
/// constant term is present, and whether it accumulates AOVs.
template <typename RuleT, typename ExtinctionT, EmissionKind Emission, LightKind Lights, bool Constant, bool Aovs,
          bool Tint = false>
struct Kernel {
    using Spectrum = typename ExtinctionT::Spectrum;

    /// Render every pixel of c.image.
    static RenderStats run(const KernelContext& c);

    template <template <typename> class SamplerT, bool Dense>
    static RenderStats runPath(const KernelContext& c);
};

template <typename RuleT, typename ExtinctionT, EmissionKind Emission, LightKind Lights, bool Constant, bool Aovs,
          bool Tint>
RenderStats
Kernel<RuleT, ExtinctionT, Emission, Lights, Constant, Aovs, Tint>::run(const KernelContext& c)
{
    const bool dense = c.denseDensity != nullptr;
    RenderStats stats;
    if (c.sampler == SamplerKind::Nearest) {
        stats = dense ? runPath<NearestSampler, true>(c) : runPath<NearestSampler, false>(c);
    } else {
        stats = dense ? runPath<TrilinearSampler, true>(c) : runPath<TrilinearSampler, false>(c);
    }
    stats.kernel = "product/sum, scalar";
    return stats;
}

template <typename RuleT, typename ExtinctionT, EmissionKind Emission, LightKind Lights, bool Constant, bool Aovs,
          bool Tint>
template <template <typename> class SamplerT, bool Dense>
RenderStats
Kernel<RuleT, ExtinctionT, Emission, Lights, Constant, Aovs, Tint>::runPath(const KernelContext& c)
{
    // The voxel source of this path: the tree's bricks, or the dense copy.
    using Path = detail::VoxelPath<Dense>;
    using Voxels = typename Path::Voxels;
    using Walker = typename Path::Walker;
    auto voxels = [](const LeafBricks* bricks, const DenseGrid* dense) { return Path::voxels(bricks, dense); };
    auto walker = [&]() { return Path::walker(c); };

    // The medium's parts, as this kernel's template arguments chose them.
    const ExtinctionT extinction = detail::extinctionOf<ExtinctionT>(c);
    auto emission = [&]() {
        if constexpr (Emission == EmissionKind::Field) {
            return FieldEmission<SamplerT<Voxels>>{SamplerT<Voxels>(voxels(c.fieldBricks, c.denseField)), c.emission};
        } else if constexpr (Emission == EmissionKind::Density) {
            return DensityEmission{c.emission};
        } else {
            return NoEmission{};
        }
    };
    using Marcher = ShadowMarcher<SamplerT<Voxels>, Walker>;
    using CacheSampler = ShadowLookup<Marcher>;
    auto lights = [&]() {
        if constexpr (Lights == LightKind::None) {
            return NoLights{};
        } else {
            Marcher marcher(SamplerT<Voxels>(voxels(c.densityBricks, c.denseDensity)), walker(), c.box, c.shadowDt,
                            c.backgroundDensity, c.shadowStopDepth);
            std::vector<CacheSampler> caches;
            for (const IndexLight& l : c.lights) {
                if (l.cache < 0) continue;
                if (const ShadowMap* map = c.shadowMaps[l.cache]) {
                    caches.emplace_back(MappedShadowDepth<Marcher>(*map, marcher, l.toLightIndex, c.box, c.sampler,
                                                                   c.shadowStopDepth));
                } else {
                    caches.emplace_back(CachedShadowDepth<Marcher>(*c.shadowCaches[l.cache], marcher, l.toLightIndex,
                                                                   c.box, c.sampler));
                }
            }
            return SingleScattering<Spectrum, Marcher, CacheSampler>(c.lights, c.albedo,
                                                                     Spectrum(extinction.sigmaPerValue), c.anisotropy,
                                                                     *c.map, std::move(marcher), std::move(caches));
        }
    };
    auto tint = [&]() {
        if constexpr (Tint) {
            using Colour = GridTint<ColorSampler>;
            return c.color ? Colour{ColorSampler(c.color->tree()), openvdb::Vec3d(c.color->background())} : Colour{};
        } else {
            return NoTint{};
        }
    };
    using Medium = SceneMedium<SamplerT<Voxels>, ExtinctionT, decltype(emission()), decltype(lights()), Constant,
                               decltype(tint())>;
    using AovT = std::conditional_t<Aovs, RayAovs, NoAovs>;

    /// The per-thread state: copied from the prototype once per thread.
    struct Worker {
        Medium medium;
        std::optional<Walker> spans;
        AovT aov;
    };
    const Worker prototype{Medium(SamplerT<Voxels>(voxels(c.densityBricks, c.denseDensity)), extinction, emission(), lights(),
                                  c.constant, c.backgroundDensity, c.backgroundEmission, tint()),
                           c.topology && !Dense ? std::optional<Walker>(walker()) : std::optional<Walker>(),
                           AovT()};
    tbb::enumerable_thread_specific<Worker> workers(prototype);
    const detail::AovLayers layers(c);
    const std::size_t lightCount = c.lights.size();

    RenderStats stats = forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
        Worker& w = workers.local();
        if constexpr (Aovs) {
            if (w.aov.scatterPerLight.size() != lightCount) w.aov.scatterPerLight.resize(lightCount);
            if (c.deep && !w.aov.recordSteps) w.aov.recordDeep(c.deepLayers, lightCount);
        }
        for (int i = x0; i < x1; ++i) detail::tracePixel<RuleT, Spectrum, Aovs>(c, w, layers, i, j, s);
    });
    for (const Worker& w : workers) stats.shadowSamples += w.medium.shadowSamples();
    return stats;
}

} // namespace zeta
