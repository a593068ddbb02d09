#pragma once
/// @file depth_kernel.h
/// @brief The kernel of rays whose source is constant along them (absorption only, a constant
/// source, the ambient): one density integral and one exp per ray (depth_march.h).
///
/// render() takes it for the riemann rule without lights, colour grid or AOVs (the AOVs need T
/// sample by sample), and without emission grids other than the density emitting linearly in
/// itself: riemann's emission term j dt (1 - zeta) / x with j = e * density and x = sigma *
/// density * dt is (e / sigma) (1 - zeta), a constant source, so that sum telescopes too, to
/// e D phi(sigma D) with phi(x) = (1 - e^-x) / x (finite where sigma is 0). Its image is the
/// product/sum kernel's to rounding (TelescopedKernel tests pin it).

#include "integrate/depth_march.h"
#include "render/kernel.h"
#include "vdb/brick_run_sampler.h"

#include <cmath>
#include <limits>
#include <string>

namespace zeta {

/// @brief The telescoped kernel, grey (double) or per channel (Vec3d) extinction.
template <typename SpectrumT>
struct DepthKernel {
    /// Render every pixel of c.image.
    static RenderStats run(const KernelContext& c)
    {
        const bool dense = c.denseDensity != nullptr;
        // SIMD runs need the bricks' table; a grid read from its leaves takes the scalar stencils.
        const bool simd = !dense && c.sampler == SamplerKind::Trilinear && c.sumBrickRun &&
                          c.densityBricks->table().entries != nullptr;
        RenderStats stats;
        if (dense) {
            stats = c.sampler == SamplerKind::Nearest ? runPath<NearestSampler<DenseVoxels>, true>(c)
                                                      : runPath<TrilinearSampler<DenseVoxels>, true>(c);
        } else if (c.sampler == SamplerKind::Nearest) {
            stats = runPath<NearestSampler<BrickVoxels>, false>(c);
        } else {
            stats = simd ? runPath<BrickRunSampler, false>(c) : runPath<TrilinearSampler<BrickVoxels>, false>(c);
        }
        stats.kernel = "optical depth (telescoped), " + std::string(simd ? nameOf(c.simd) : "scalar");
        return stats;
    }

    /// @brief The density integral past which every channel's T is below minTransmittance
    /// (inf where a channel has no extinction, or nothing stops rays).
    static double stopDepth(const KernelContext& c, const SpectrumT& sigma)
    {
        const double sigmaMin = minChannel(sigma);
        return c.minTransmittance > 0.0 && sigmaMin > 0.0 ? -std::log(c.minTransmittance) / sigmaMin
                                                          : std::numeric_limits<double>::infinity();
    }

    template <typename Sampler, bool Dense>
    static Sampler sampler(const KernelContext& c)
    {
        if constexpr (std::is_same_v<Sampler, BrickRunSampler>) {
            return BrickRunSampler(*c.densityBricks, c.sumBrickRun);
        } else {
            return Sampler(detail::VoxelPath<Dense>::voxels(c.densityBricks, c.denseDensity));
        }
    }

    template <typename Sampler, bool Dense>
    static RenderStats runPath(const KernelContext& c)
    {
        using Path = detail::VoxelPath<Dense>;
        using Walker = typename Path::Walker;
        struct Worker {
            Sampler density;
            std::optional<Walker> spans;
        };
        const SpectrumT sigma = detail::extinctionOf<LinearExtinction<SpectrumT>>(c).sigmaPerValue;
        const double stop = stopDepth(c, sigma);
        // The source every step carries: riemann's g = L (1 - zeta) sums to L (1 - T).
        const openvdb::Vec3d L = c.constant.source + c.constant.ambient;
        const openvdb::Vec3d e = c.densityEmitsLinearly ? c.emissionPerDensity : openvdb::Vec3d(0.0);
        const openvdb::Vec3d sigmaRgb = toRgb(sigma);
        const Worker prototype{sampler<Sampler, Dense>(c),
                               c.topology && !Dense ? std::optional<Walker>(Path::walker(c)) : std::optional<Walker>()};
        tbb::enumerable_thread_specific<Worker> workers(prototype);

        return forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
            Worker& w = workers.local();
            for (int i = x0; i < x1; ++i) {
                const detail::PixelRay pr = detail::pixelRay(c, i, j);
                ++s.rays;
                SpectrumT T(1.0), alpha(0.0);
                double D = 0.0;
                if (pr.lattice) {
                    const RayLattice& ray = *pr.lattice;
                    DepthResult r;
                    if (w.spans && !c.wholeRays) {
                        w.spans->start(ray.entry, ray.dir, ray.length);
                        r = integrateDepth(ray, *w.spans, w.density, c.backgroundDensity, stop);
                    } else {
                        r = integrateDepth(ray, WholeRay(ray.length), w.density, c.backgroundDensity, stop);
                    }
                    detail::countRay(s, ray, r);
                    s.cappedRays += pr.capped ? 1 : 0;
                    T = perChannel(sigma, [&](double sc) { return std::exp(-sc * r.D); });
                    alpha = perChannel(sigma, [&](double sc) { return -std::expm1(-sc * r.D); });
                    D = r.D;
                }
                // Only an emitting density pays for phi: the other sources have e = 0.
                openvdb::Vec3d emitted(0.0);
                if (c.densityEmitsLinearly) {
                    for (int ch = 0; ch < 3; ++ch) emitted[ch] = e[ch] * D * OpticalTable::phi(sigmaRgb[ch] * D);
                }
                const openvdb::Vec3d rgb = L * toRgb(alpha) + emitted + c.I0 * toRgb(T);
                float* px = c.image->pixel(i, j);
                px[0] = float(rgb[0]), px[1] = float(rgb[1]), px[2] = float(rgb[2]);
                px[3] = float(meanChannel(alpha));
            }
        });
    }
};

} // namespace zeta
