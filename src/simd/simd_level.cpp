#include "simd/simd_level.h"

#include "core/thread_sanitizer.h"

#include <string>

namespace zeta {

bool
simdSupported(SimdMode mode)
{
    // libgcc's checks include the OS's support for the wider registers (XCR0).
    switch (mode) {
    case SimdMode::Auto:
    case SimdMode::Off: return true;
    case SimdMode::Avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdMode::Avx512:
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512dq") && simdSupported(SimdMode::Avx2);
    }
    return false;
}

SimdMode
resolveSimd(SimdMode mode)
{
    if (mode == SimdMode::Auto) {
#ifdef ZETA_THREAD_SANITIZER
        // Why scalar under ThreadSanitizer: a lane finds a brick another thread filled through
        // the table's entry, stored with release and read by a gather that TSan does not see,
        // so it would report the brick's values as a race. x86 orders those loads; the scalar
        // path (acquire loads) is what TSan can check.
        return SimdMode::Off;
#endif
        if (simdSupported(SimdMode::Avx512)) return SimdMode::Avx512;
        return simdSupported(SimdMode::Avx2) ? SimdMode::Avx2 : SimdMode::Off;
    }
    if (!simdSupported(mode)) {
        throw InputError("--simd " + std::string(nameOf(mode)) + ": this CPU does not have these instructions (--simd " +
                         std::string(nameOf(resolveSimd(SimdMode::Auto))) + " is the widest it has)");
    }
    return mode;
}

namespace {

/// The kernels of one resolved mode (none for Off).
struct Kernels {
    SumBrickRun sum = nullptr;
    MarchShadowRays march = nullptr;
    SampleBoxPoints box = nullptr;
    MarchEmissionRun emission = nullptr;
};

Kernels
kernelsOf(SimdMode resolved)
{
    switch (resolved) {
    case SimdMode::Avx512: return {&sumBrickRunAvx512, &marchShadowRaysAvx512, &sampleBoxPointsAvx512, &marchEmissionRunAvx512};
    case SimdMode::Avx2: return {&sumBrickRunAvx2, &marchShadowRaysAvx2, &sampleBoxPointsAvx2, &marchEmissionRunAvx2};
    case SimdMode::Auto:
    case SimdMode::Off: break;
    }
    return {};
}

} // namespace

SumBrickRun
sumBrickRunFor(SimdMode resolved)
{
    return kernelsOf(resolved).sum;
}

MarchShadowRays
marchShadowRaysFor(SimdMode resolved)
{
    return kernelsOf(resolved).march;
}

SampleBoxPoints
sampleBoxPointsFor(SimdMode resolved)
{
    return kernelsOf(resolved).box;
}

MarchEmissionRun
marchEmissionRunFor(SimdMode resolved)
{
    return kernelsOf(resolved).emission;
}

} // namespace zeta
