#include "render/kernels.h"

namespace zeta {

RenderStats
runSingleScattering(const KernelContext& c, const EffectSet& e)
{
    // Why one kernel per spectrum and emission: the colour grid (white without one) and the
    // AOVs (written only where asked) are always in; beside a sample's shadow rays they cost
    // little, and as template arguments they quadrupled the lit kernels to compile. Shadow
    // rays and caches are chosen light by light at run time (IndexLight::cache). The constant
    // terms (two vector adds) ride along: a lit scene rarely lacks ambient.
    constexpr LightKind L = LightKind::SingleScattering;
    using Grey = LinearExtinction<double>;
    using Rgb = LinearExtinction<openvdb::Vec3d>;
    if (e.chromatic) {
        return e.emission ? Kernel<RiemannRule, Rgb, EmissionKind::Field, L, true, true, true>::run(c)
                          : Kernel<RiemannRule, Rgb, EmissionKind::None, L, true, true, true>::run(c);
    }
    return e.emission ? Kernel<RiemannRule, Grey, EmissionKind::Field, L, true, true, true>::run(c)
                      : Kernel<RiemannRule, Grey, EmissionKind::None, L, true, true, true>::run(c);
}

} // namespace zeta
