/// @file kernels_avx512.cpp
/// @brief The SIMD kernels with 8 lanes of AVX-512 (compiled with -mavx512f -mavx512vl
/// -mavx512dq -mfma).

#include "simd/lanes_avx512.h"

#include "simd/box_samples_kernel.h"
#include "simd/brick_run_kernel.h"
#include "simd/emission_run_kernel.h"
#include "simd/shadow_rays_kernel.h"

namespace zeta {

BrickRunSum
sumBrickRunAvx512(const BrickRun& run, double limit)
{
    return sumBrickRunLanes<Avx512Lanes>(run, limit);
}

EmissionRunEnd
marchEmissionRunAvx512(const EmissionRun& run, EmissionRay& ray)
{
    return marchEmissionRunLanes<Avx512Lanes>(run, ray);
}

void
marchShadowRaysAvx512(const ShadowLight& light, const ShadowRay* rays, int count, double* depth, ShadowLanes& lanes)
{
    marchShadowRaysLanes<Avx512Lanes>(light, rays, count, depth, lanes);
}

int
sampleBoxPointsAvx512(const BoxSamplePoints& points, double* d)
{
    return sampleBoxPointsLanes<Avx512Lanes>(points, d);
}

} // namespace zeta
