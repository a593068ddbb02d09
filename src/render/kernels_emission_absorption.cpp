#include "integrate/cell_march.h"
#include "integrate/linear_march.h"
#include "render/depth_kernel.h"
#include "render/emission_run_kernel.h"
#include "render/kernels.h"

#include <optional>

namespace zeta {

namespace {

/// The SIMD product/sum kernel of a grey emitting medium, where the context's path runs it.
template <typename RuleT, EmissionSource Source>
std::optional<RenderStats>
runEmissionRuns(const KernelContext& c, bool constant)
{
    if (constant) {
        using K = EmissionRunKernel<RuleT, Source, true>;
        if (K::applies(c)) return K::run(c);
    } else {
        using K = EmissionRunKernel<RuleT, Source, false>;
        if (K::applies(c)) return K::run(c);
    }
    return std::nullopt;
}

/// Riemann kernels without lights: each combination of emission, constant term and AOVs, and
/// a colour grid where there is something for it to tint (emission, or the constant terms'
/// ambient). A source constant along every ray takes the telescoped kernel unless AOVs need T
/// sample by sample: the constant terms, and the density emitting linearly in itself (its
/// source j / sigma_t is then a constant too); not a colour grid, nor any other emission.
template <typename ExtinctionT>
RenderStats
runRiemann(const KernelContext& c, const EffectSet& e, bool aovs)
{
    if (!e.tint && !aovs && (!e.emission || c.densityEmitsLinearly)) {
        return DepthKernel<typename ExtinctionT::Spectrum>::run(c);
    }
    auto withAovs = [&](auto emission, auto constant, auto tint) {
        constexpr EmissionKind E = decltype(emission)::value;
        constexpr bool C = decltype(constant)::value, T = decltype(tint)::value;
        return aovs ? Kernel<RiemannRule, ExtinctionT, E, LightKind::None, C, true, T>::run(c)
                    : Kernel<RiemannRule, ExtinctionT, E, LightKind::None, C, false, T>::run(c);
    };
    using None = std::integral_constant<EmissionKind, EmissionKind::None>;
    using Field = std::integral_constant<EmissionKind, EmissionKind::Field>;
    using Density = std::integral_constant<EmissionKind, EmissionKind::Density>;
    using Yes = std::true_type;
    using No = std::false_type;
    // A grey emitting medium: in SIMD where the path allows.
    if constexpr (std::is_same_v<ExtinctionT, LinearExtinction<double>>) {
        if (e.emission && !e.tint && !aovs) {
            const std::optional<RenderStats> stats =
                c.fieldIsDensity ? runEmissionRuns<RiemannRule, EmissionSource::Density>(c, e.constant)
                                 : runEmissionRuns<RiemannRule, EmissionSource::Field>(c, e.constant);
            if (stats) return *stats;
        }
    }
    // The density grid emitting through the field's table: one sample serves both terms.
    if (e.emission && c.fieldIsDensity && !e.tint) {
        return e.constant ? withAovs(Density{}, Yes{}, No{}) : withAovs(Density{}, No{}, No{});
    }
    if (e.emission) {
        if (e.tint) return e.constant ? withAovs(Field{}, Yes{}, Yes{}) : withAovs(Field{}, No{}, Yes{});
        return e.constant ? withAovs(Field{}, Yes{}, No{}) : withAovs(Field{}, No{}, No{});
    }
    if (e.tint) return withAovs(None{}, Yes{}, Yes{});  // tinting the ambient: the constant terms are on
    return e.constant ? withAovs(None{}, Yes{}, No{}) : withAovs(None{}, No{}, No{});
}

/// The linear and exact rules' grey constant-source model, as the accuracy study runs it.
template <typename MarchF>
RenderStats
runGreyConstantSource(const KernelContext& c, MarchF&& march)
{
    const EmissionAbsorption m{c.sigmaPerValue[0], c.constant.source, c.backgroundDensity, c.minTransmittance};
    auto run = [&](auto sampler, auto dense) {
        using Sampler = decltype(sampler);
        constexpr bool Dense = decltype(dense)::value;
        struct Worker {
            Sampler density;
            std::optional<SpanWalker> walker;
        };
        auto source = [&]() {
            if constexpr (Dense) {
                return Sampler(DenseVoxels(*c.denseDensity));
            } else {
                return Sampler(BrickVoxels(*c.densityBricks));
            }
        };
        Worker prototype{source(), std::nullopt};
        if constexpr (!Dense) prototype.walker.emplace(*c.topology);
        tbb::enumerable_thread_specific<Worker> workers(prototype);
        return forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
            Worker& w = workers.local();
            for (int i = x0; i < x1; ++i) {
                const detail::PixelRay pr = detail::pixelRay(c, i, j);
                float* px = c.image->pixel(i, j);
                ++s.rays;
                RayResult r;
                if (pr.lattice) {
                    const RayLattice& ray = *pr.lattice;
                    if (w.walker) {
                        w.walker->start(ray.entry, ray.dir, ray.length);
                        r = march(ray, *w.walker, w.density, m);
                    } else {
                        r = march(ray, WholeRay(ray.length), w.density, m);
                    }
                    detail::countRay(s, ray, r);
                    s.cappedRays += pr.capped ? 1 : 0;
                }
                const openvdb::Vec3d rgb = r.C + c.I0 * r.T;
                px[0] = float(rgb[0]), px[1] = float(rgb[1]), px[2] = float(rgb[2]), px[3] = float(r.alpha);
            }
        });
    };
    const bool dense = c.denseDensity != nullptr;
    if (c.sampler == SamplerKind::Nearest) {
        using S = NearestSampler<BrickVoxels>;
        using D = NearestSampler<DenseVoxels>;
        return dense ? run(D(DenseVoxels(*c.denseDensity)), std::true_type{})
                     : run(S(BrickVoxels(*c.densityBricks)), std::false_type{});
    }
    using S = TrilinearSampler<BrickVoxels>;
    using D = TrilinearSampler<DenseVoxels>;
    return dense ? run(D(DenseVoxels(*c.denseDensity)), std::true_type{})
                 : run(S(BrickVoxels(*c.densityBricks)), std::false_type{});
}

} // namespace

RenderStats
runEmissionAbsorption(const KernelContext& c, const EffectSet& e, Quadrature rule, bool aovs)
{
    switch (rule) {
    case Quadrature::Max:
        // Max's rule differs from riemann only in g: an absorption-only scene takes riemann's kernel.
        if (e.constant || e.emission) {
            if (!aovs) {
                if (const auto stats = runEmissionRuns<MaxRule, EmissionSource::None>(c, true)) return *stats;
            }
            return Kernel<MaxRule, LinearExtinction<double>, EmissionKind::None, LightKind::None, true, false>::run(c);
        }
        break;
    case Quadrature::Linear:
        return runGreyConstantSource(c, [&](const RayLattice& ray, auto&& spans, auto& density,
                                            const EmissionAbsorption& m) {
            return marchRayLinear(ray, spans, density, c.zeta, m);
        });
    case Quadrature::Exact:
        return runGreyConstantSource(c, [](const RayLattice& ray, auto&& spans, auto& density,
                                           const EmissionAbsorption& m) { return marchRayCells(ray, spans, density, m); });
    case Quadrature::Riemann: break;
    }
    return e.chromatic ? runRiemann<LinearExtinction<openvdb::Vec3d>>(c, e, aovs)
                       : runRiemann<LinearExtinction<double>>(c, e, aovs);
}

} // namespace zeta
