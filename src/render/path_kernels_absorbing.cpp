/// @file path_kernels_absorbing.cpp
/// @brief The path kernels of a medium that does not scatter: emission and absorption.

#include "render/kernels.h"
#include "render/path_kernel.h"

namespace zeta {

RenderStats
detail::runAbsorbingPaths(const KernelContext& c, EmissionKind emission)
{
    switch (emission) {
    case EmissionKind::Field: return PathKernel<false, false, EmissionKind::Field>::run(c);
    case EmissionKind::Density: return PathKernel<false, false, EmissionKind::Density>::run(c);
    case EmissionKind::None: break;
    }
    return PathKernel<false, false, EmissionKind::None>::run(c);
}

} // namespace zeta
