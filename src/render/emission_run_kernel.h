#pragma once
/// @file emission_run_kernel.h
/// @brief The product/sum kernel of grey emitting media in SIMD (emission_run_medium.h):
/// emission from a field or from the density's table (riemann), or a constant source under
/// Max's rule, where the source varies along the ray and the sum does not telescope.
///
/// runEmissionAbsorption takes it for the sparse trilinear path without AOVs or colour grid,
/// with --zeta table and a SIMD form; its image is the scalar product/sum's to rounding
/// (SimdRender tests pin it).

#include "render/emission_run_medium.h"
#include "render/kernel.h"

#include <algorithm>
#include <optional>
#include <string>

namespace zeta {

template <typename RuleT, EmissionSource Source, bool Constant>
struct EmissionRunKernel {
    using Medium = EmissionRunMedium<Source, Constant>;

    /// Whether the context's path can run it: the sparse trilinear path with the bricks'
    /// tables, a SIMD form, and 1 - zeta from the opacity table.
    static bool applies(const KernelContext& c)
    {
        const bool fieldTable = Source != EmissionSource::Field || c.fieldBricks->table().entries != nullptr;
        return c.denseDensity == nullptr && c.topology && !c.wholeRays && c.sampler == SamplerKind::Trilinear &&
               c.marchEmissionRun && c.zeta.table && c.zeta.thickStepDepth > 0.0 &&
               c.densityBricks->table().entries != nullptr && fieldTable;
    }

    /// Render every pixel of c.image; applies(c) must hold.
    static RenderStats run(const KernelContext& c)
    {
        struct Worker {
            Medium medium;
            std::optional<SpanWalker> spans;
            NoAovs aov;
        };
        const Worker prototype{Medium(scalarMedium(c), runOf(c), c.marchEmissionRun), SpanWalker(*c.topology), NoAovs()};
        tbb::enumerable_thread_specific<Worker> workers(prototype);
        const detail::AovLayers layers(c);
        RenderStats stats = forEachPixelRow(c.image->window, *c.control, [&](int x0, int j, int x1, RenderStats& s) {
            Worker& w = workers.local();
            for (int i = x0; i < x1; ++i) detail::tracePixel<RuleT, double, false>(c, w, layers, i, j, s);
        });
        stats.kernel = "product/sum, " + std::string(nameOf(c.simd));
        return stats;
    }

private:
    static typename Medium::Scalar scalarMedium(const KernelContext& c)
    {
        using Sampler = TrilinearSampler<BrickVoxels>;
        auto emission = [&]() {
            if constexpr (Source == EmissionSource::Field) {
                return FieldEmission<Sampler>{Sampler(BrickVoxels(*c.fieldBricks)), c.emission};
            } else if constexpr (Source == EmissionSource::Density) {
                return DensityEmission{c.emission};
            } else {
                return NoEmission{};
            }
        };
        return typename Medium::Scalar(Sampler(BrickVoxels(*c.densityBricks)),
                                       detail::extinctionOf<LinearExtinction<double>>(c), emission(), NoLights{},
                                       c.constant, c.backgroundDensity, c.backgroundEmission);
    }

    static EmissionRun runOf(const KernelContext& c)
    {
        const bool field = Source == EmissionSource::Field, emits = Source != EmissionSource::None;
        return emissionRunOf(*c.densityBricks, field ? c.fieldBricks : nullptr, c.zeta, emits ? c.emission : nullptr,
                             c.sigmaPerValue[0], Constant ? c.constant.source + c.constant.ambient : openvdb::Vec3d(0.0));
    }
};

} // namespace zeta
