#pragma once
/// @file path_kernel.h
/// @brief The per-pixel work of --integrator path: each pixel's paths (path_tracer.h), their
/// mean and its variance, until the pixel has its samples or meets the tolerance.
///
/// render() picks one PathKernel<...>::run for the effects the scene has; they are
/// instantiated in path_kernels_*.cpp. A pixel's paths take their random numbers from streams
/// keyed by the seed, the pixel and the path's number (path_random.h), so the image is
/// bit-identical at any thread count and across crops and tiles.

#include "integrate/pixel_estimate.h"
#include "render/kernel.h"
#include "render/path_tracer.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <vector>

namespace zeta {

/// @brief The path-tracing kernel of one effect set.
/// @tparam Scatter the medium scatters; @tparam Lights next-event estimation toward lights;
/// @tparam Emission the emission term (None, Field or Density)
template <bool Scatter, bool Lights, EmissionKind Emission>
struct PathKernel {
    static RenderStats run(const KernelContext& c);

    template <template <typename> class SamplerT, bool Dense>
    static RenderStats runPath(const KernelContext& c);
};

namespace detail {

/// What a pixel's paths summed beside their RGB estimate, for its alpha and AOVs.
struct PathPixel {
    PixelEstimate rgb;
    openvdb::Vec3d emission{0.0}, scatter{0.0};
    std::vector<openvdb::Vec3d> perLight;
    std::uint64_t collided = 0, samples = 0;

    void reset(std::size_t lights)
    {
        rgb = PixelEstimate{};
        emission = scatter = openvdb::Vec3d(0.0);
        perLight.assign(lights, openvdb::Vec3d(0.0));
        collided = samples = 0;
    }
};

/// Writes pixel (i, j) of c.image from its paths: RGB their mean, alpha the share whose primary
/// flight ended in the medium (an unbiased estimate of 1 - T), and the AOVs.
inline void
writePathPixel(const KernelContext& c, const AovLayers& layers, float* variance[3], int i, int j, const PathPixel& p)
{
    const double n = double(p.rgb.n);
    float* px = c.image->pixel(i, j);
    for (int ch = 0; ch < 3; ++ch) px[ch] = float(p.rgb.mean[ch]);
    const double alpha = double(p.collided) / n;
    px[3] = float(alpha);
    const std::size_t at = c.image->indexOf(i, j);
    const openvdb::Vec3d v = p.rgb.varianceOfMean();
    for (int ch = 0; ch < 3; ++ch) {
        if (layers.T[ch]) layers.T[ch][at] = float(1.0 - alpha);
        if (layers.emission[ch]) layers.emission[ch][at] = float(p.emission[ch] / n);
        if (layers.scatter[ch]) layers.scatter[ch][at] = float(p.scatter[ch] / n);
        if (variance[ch]) variance[ch][at] = float(v[ch]);
        for (std::size_t l = 0; l < layers.perLight.size() / 3; ++l) {
            layers.perLight[3 * l + ch][at] = float(p.perLight[l][ch] / n);
        }
    }
    if (layers.samples) layers.samples[at] = float(p.samples);
}

} // namespace detail

template <bool Scatter, bool Lights, EmissionKind Emission>
RenderStats
PathKernel<Scatter, Lights, Emission>::run(const KernelContext& c)
{
    RenderStats stats = detail::runOnSamplerAndPath<PathKernel>(c);
    stats.kernel = "path tracing: delta tracking" + std::string(Lights ? ", next-event estimation by ratio tracking" : "") +
                   ", scalar";
    return stats;
}

template <bool Scatter, bool Lights, EmissionKind Emission>
template <template <typename> class SamplerT, bool Dense>
RenderStats
PathKernel<Scatter, Lights, Emission>::runPath(const KernelContext& c)
{
    using Path = detail::VoxelPath<Dense>;
    using Voxels = typename Path::Voxels;
    using Sampler = SamplerT<Voxels>;
    auto voxels = [](const LeafBricks* bricks, const DenseGrid* dense) { return Path::voxels(bricks, dense); };
    auto emission = [&]() {
        if constexpr (Emission == EmissionKind::Field) {
            return FieldEmission<Sampler>{Sampler(voxels(c.fieldBricks, c.denseField)), c.emission};
        } else if constexpr (Emission == EmissionKind::Density) {
            return DensityEmission{c.emission};
        } else {
            return NoEmission{};
        }
    };
    using Tracer = PathTracer<Sampler, decltype(emission()), Scatter, Lights>;
    using Colour = GridTint<Vec3Sampler>;
    const Colour tint = c.color ? Colour{Vec3Sampler(c.color->tree()), openvdb::Vec3d(c.color->background())} : Colour{};

    /// The per-thread state: copied from the prototype once per thread.
    struct Worker {
        Tracer tracer;
        detail::PathPixel pixel;
        PathRadiance path;
    };
    const Worker prototype{Tracer(c, Sampler(voxels(c.densityBricks, c.denseDensity)), emission(), tint), {}, {}};
    tbb::enumerable_thread_specific<Worker> workers(prototype);
    const detail::AovLayers layers(c);
    float* variance[3] = {c.layer("variance.R"), c.layer("variance.G"), c.layer("variance.B")};
    const std::size_t lightCount = c.aovPerLight ? c.lights.size() : 0;
    const int first = c.path.spp;

    RenderStats stats = forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
        Worker& w = workers.local();
        for (int i = x0; i < x1; ++i) {
            const detail::PixelRay pr = detail::pixelRay(c, i, j);
            detail::PathPixel& p = w.pixel;
            p.reset(lightCount);
            if (!pr.lattice) {
                // Every path of a pixel that misses the box sees the background alone: no noise.
                p.rgb.add(c.I0);
                s.rays += std::uint64_t(first);
                detail::writePathPixel(c, layers, variance, i, j, p);
                continue;
            }
            const std::uint64_t before = w.tracer.counts().samples + w.tracer.counts().shadowSamples;
            int target = first;
            for (int k = 0;;) {
                for (; k < target; ++k) {
                    PathRandom rng(c.seed, i, j, std::uint64_t(k));
                    w.tracer.trace(pr, rng, w.path, lightCount ? p.perLight.data() : nullptr);
                    p.rgb.add(w.path.L());
                    p.emission += w.path.emission;
                    p.scatter += w.path.scatter;
                    p.collided += w.path.primaryCollided ? 1 : 0;
                }
                // --tolerance: double the pixel's paths until its standard error meets it.
                if (!(c.path.tolerance > 0.0) || p.rgb.standardError() <= c.path.tolerance) break;
                if (target == kMaxPathSamples) {
                    ++s.pixelsAboveTolerance;
                    break;
                }
                target = int(std::min<std::int64_t>(2 * std::int64_t(target), kMaxPathSamples));
            }
            p.samples = w.tracer.counts().samples + w.tracer.counts().shadowSamples - before;
            s.rays += std::uint64_t(target);
            s.raysHit += std::uint64_t(target);
            detail::writePathPixel(c, layers, variance, i, j, p);
        }
    });
    for (const Worker& w : workers) {
        const PathCounts& n = w.tracer.counts();
        stats.samples += n.samples;
        stats.shadowSamples += n.shadowSamples;
        stats.scatterings += n.scatterings;
        stats.majorantViolations += n.violations;
    }
    return stats;
}

} // namespace zeta
