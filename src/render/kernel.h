#pragma once
/// @file kernel.h
/// @brief The per-pixel work of a render, specialized at compile time for one effect set.
///
/// render() (renderer.cpp) resolves the scene into a KernelContext and picks one
/// Kernel<...>::run; the kernels are instantiated in kernels_*.cpp, a file per family, so
/// they compile in parallel. Each one walks every pixel in parallel over image tiles with a
/// per-thread worker that owns its accessors, span walkers and AOV accumulators.

#include "render/deep_pixel.h"
#include "render/kernel_context.h"
#include "render/pixel_loop.h"
#include "render/render_budget.h"
#include "vdb/span_walker.h"

#include <openvdb/openvdb.h>
#include <tbb/enumerable_thread_specific.h>

#include <functional>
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

namespace detail {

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

/// @brief K::runPath for the context's sampler (nearest or trilinear) and voxel path (the
/// tree's bricks, or the dense copy): the four instances a kernel family compiles.
template <typename K>
RenderStats
runOnSamplerAndPath(const KernelContext& c)
{
    const bool dense = c.denseDensity != nullptr;
    if (c.sampler == SamplerKind::Nearest) {
        return dense ? K::template runPath<NearestSampler, true>(c) : K::template runPath<NearestSampler, false>(c);
    }
    return dense ? K::template runPath<TrilinearSampler, true>(c) : K::template runPath<TrilinearSampler, false>(c);
}

/// Writes pixel @a pixel's AOVs from what its ray accumulated.
template <typename AovT>
void
writeAovs(const AovLayers& layers, std::size_t pixel, const openvdb::Vec3d& T, const AovT& aov, std::uint64_t samples)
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
    if (layers.samples) layers.samples[pixel] = float(samples);
}

/// Ray @a pr's march through worker @a w's medium (its AOVs reset for it), what it did added to @a s.
template <typename RuleT, typename Spectrum, bool Aovs, typename WorkerT>
BasicRayResult<Spectrum>
marchPixelRay(const KernelContext& c, WorkerT& w, const PixelRay& pr, RenderStats& s)
{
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
    return r;
}

/// @brief Pixel (i, j) of a moving medium: c.motionSamples rays, each at its own time of the
/// shutter (stratified, shutterJitter within each stratum), the pixel and its AOVs their mean.
template <typename RuleT, typename Spectrum, bool Aovs, typename WorkerT>
void
traceMovingPixel(const KernelContext& c, WorkerT& w, const AovLayers& layers, const PixelRay& pr, int i, int j,
                 RenderStats& s)
{
    const int n = c.motionSamples;
    openvdb::Vec3d rgb(0.0), T(0.0);
    double alpha = 0.0;
    std::uint64_t samples = 0;
    if constexpr (Aovs) w.mean.reset(0.0);
    for (int k = 0; k < n; ++k) {
        const double frames = c.shutterOpen + (c.shutterClose - c.shutterOpen) * (k + shutterJitter(c.seed, i, j, k)) / n;
        w.medium.setTime(frames / c.fps);
        const BasicRayResult<Spectrum> r = marchPixelRay<RuleT, Spectrum, Aovs>(c, w, pr, s);
        const openvdb::Vec3d Tk = toRgb(r.T);
        rgb += r.C + c.I0 * Tk;
        T += Tk;
        alpha += meanChannel(r.alpha);
        samples += r.samples;
        if constexpr (Aovs) {
            w.mean.emission += w.aov.emission;
            w.mean.scatter += w.aov.scatter;
            for (std::size_t l = 0; l < w.aov.scatterPerLight.size(); ++l) w.mean.scatterPerLight[l] += w.aov.scatterPerLight[l];
        }
    }
    s.rays += std::uint64_t(n - 1);
    const double inverse = 1.0 / n;
    float* px = c.image->pixel(i, j);
    px[0] = float(rgb[0] * inverse), px[1] = float(rgb[1] * inverse), px[2] = float(rgb[2] * inverse);
    px[3] = float(alpha * inverse);
    if constexpr (Aovs) {
        w.mean.emission *= inverse;
        w.mean.scatter *= inverse;
        for (openvdb::Vec3d& l : w.mean.scatterPerLight) l *= inverse;
        writeAovs(layers, c.image->indexOf(i, j), T * inverse, w.mean, samples);
    }
}

/// @brief Pixel (i, j) through worker @a w (its medium, span walker and AOVs): the ray's
/// march, the pixel's RGBA and AOVs, and what it did added to @a s.
template <typename RuleT, typename Spectrum, bool Aovs, typename WorkerT>
void
tracePixel(const KernelContext& c, WorkerT& w, const AovLayers& layers, int i, int j, RenderStats& s)
{
    const PixelRay pr = pixelRay(c, i, j);
    ++s.rays;
    if (c.velocity) return traceMovingPixel<RuleT, Spectrum, Aovs>(c, w, layers, pr, i, j, s);
    const BasicRayResult<Spectrum> r = marchPixelRay<RuleT, Spectrum, Aovs>(c, w, pr, s);
    const openvdb::Vec3d T = toRgb(r.T);
    const openvdb::Vec3d rgb = r.C + c.I0 * T;
    float* px = c.image->pixel(i, j);
    px[0] = float(rgb[0]), px[1] = float(rgb[1]), px[2] = float(rgb[2]);
    px[3] = float(meanChannel(r.alpha));
    if constexpr (Aovs) {
        writeAovs(layers, c.image->indexOf(i, j), T, w.aov, r.samples);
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
    RenderStats stats = detail::runOnSamplerAndPath<Kernel>(c);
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
            using Colour = GridTint<Vec3Sampler>;
            return c.color ? Colour{Vec3Sampler(c.color->tree()), openvdb::Vec3d(c.color->background())} : Colour{};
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
        AovT mean;  ///< a moving medium's pixel: the mean of its rays' AOVs
    };
    Worker prototype{Medium(SamplerT<Voxels>(voxels(c.densityBricks, c.denseDensity)), extinction, emission(), lights(),
                            c.constant, c.backgroundDensity, c.backgroundEmission, tint()),
                     c.topology && !Dense ? std::optional<Walker>(walker()) : std::optional<Walker>(), AovT(), AovT()};
    if (c.velocity) prototype.medium.setMotion(Motion(c.velocity->tree(), c.velocityToIndex));
    tbb::enumerable_thread_specific<Worker> workers(prototype);
    const detail::AovLayers layers(c);
    const std::size_t lightCount = c.lights.size();

    RenderStats stats = forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
        Worker& w = workers.local();
        if constexpr (Aovs) {
            if (w.aov.scatterPerLight.size() != lightCount) w.aov.scatterPerLight.resize(lightCount);
            if (w.mean.scatterPerLight.size() != lightCount) w.mean.scatterPerLight.resize(lightCount);
            if (c.deep && !w.aov.recordSteps) w.aov.recordDeep(c.deepLayers, lightCount);
        }
        for (int i = x0; i < x1; ++i) detail::tracePixel<RuleT, Spectrum, Aovs>(c, w, layers, i, j, s);
    });
    for (const Worker& w : workers) stats.shadowSamples += w.medium.shadowSamples();
    return stats;
}

} // namespace zeta
