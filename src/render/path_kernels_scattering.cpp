/// @file path_kernels_scattering.cpp
/// @brief The path kernels of a scattering medium, with and without lights, and the choice
/// between all path kernels.

#include "render/kernels.h"
#include "render/path_kernel.h"

namespace zeta {

RenderStats
detail::runScatteringPaths(const KernelContext& c, bool lights, EmissionKind emission)
{
    if (lights) {
        switch (emission) {
        case EmissionKind::Field: return PathKernel<true, true, EmissionKind::Field>::run(c);
        case EmissionKind::Density: return PathKernel<true, true, EmissionKind::Density>::run(c);
        case EmissionKind::None: break;
        }
        return PathKernel<true, true, EmissionKind::None>::run(c);
    }
    switch (emission) {
    case EmissionKind::Field: return PathKernel<true, false, EmissionKind::Field>::run(c);
    case EmissionKind::Density: return PathKernel<true, false, EmissionKind::Density>::run(c);
    case EmissionKind::None: break;
    }
    return PathKernel<true, false, EmissionKind::None>::run(c);
}

RenderStats
runPathTracing(const KernelContext& c, const EffectSet& e, bool scatters)
{
    const EmissionKind emission =
        !e.emission ? EmissionKind::None : (c.fieldIsDensity ? EmissionKind::Density : EmissionKind::Field);
    return scatters ? detail::runScatteringPaths(c, e.lights, emission) : detail::runAbsorbingPaths(c, emission);
}

} // namespace zeta
