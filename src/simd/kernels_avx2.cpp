/// @file kernels_avx2.cpp
/// @brief The SIMD kernels with 4 lanes of AVX2 (compiled with -mavx2 -mfma).

#include "simd/lanes_avx2.h"

#include "simd/box_samples_kernel.h"
#include "simd/brick_run_kernel.h"
#include "simd/emission_run_kernel.h"
#include "simd/shadow_rays_kernel.h"

namespace zeta {

BrickRunSum
sumBrickRunAvx2(const BrickRun& run, double limit)
{
    return sumBrickRunLanes<Avx2Lanes>(run, limit);
}

EmissionRunEnd
marchEmissionRunAvx2(const EmissionRun& run, EmissionRay& ray)
{
    return marchEmissionRunLanes<Avx2Lanes>(run, ray);
}

void
marchShadowRaysAvx2(const ShadowLight& light, const ShadowRay* rays, int count, double* depth, ShadowLanes& lanes)
{
    marchShadowRaysLanes<Avx2Lanes>(light, rays, count, depth, lanes);
}

int
sampleBoxPointsAvx2(const BoxSamplePoints& points, double* d)
{
    return sampleBoxPointsLanes<Avx2Lanes>(points, d);
}

} // namespace zeta
