/// @file brick_run_avx2.cpp
/// @brief sumBrickRun with 4 lanes of AVX2 (compiled with -mavx2 -mfma).

#include <immintrin.h>

#include "simd/brick_run_kernel.h"

namespace zeta {
namespace {

struct Avx2Lanes {
    using D = __m256d;
    static constexpr int N = 4;
    static D set1(double v) { return _mm256_set1_pd(v); }
    static D iota() { return _mm256_setr_pd(0, 1, 2, 3); }
    static D add(D a, D b) { return _mm256_add_pd(a, b); }
    static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
    static D floor(D a) { return _mm256_floor_pd(a); }
    static D clamp(D a, D lo, D hi) { return _mm256_min_pd(_mm256_max_pd(a, lo), hi); }
    static __m128i index(D a) { return _mm256_cvttpd_epi32(a); }
    /// The floats at base[at] and base[at + 1] of each lane, as doubles.
    static void gatherPair(const float* base, __m128i at, D& first, D& second)
    {
        const __m256 pairs = _mm256_castpd_ps(_mm256_i32gather_pd(reinterpret_cast<const double*>(base), at, 4));
        const __m256 split = _mm256_permutevar8x32_ps(pairs, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7));
        first = _mm256_cvtps_pd(_mm256_castps256_ps128(split));
        second = _mm256_cvtps_pd(_mm256_extractf128_ps(split, 1));
    }
    /// a + (b - a) * f, as trilinearBlend forms it.
    static D lerp(D a, D b, D f) { return _mm256_fmadd_pd(_mm256_sub_pd(b, a), f, a); }
    static D firstLanes(D a, int m)
    {
        return _mm256_and_pd(a, _mm256_cmp_pd(iota(), _mm256_set1_pd(double(m)), _CMP_LT_OQ));
    }
    static double reduce(D a)
    {
        const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
        return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
    }
    static void store(double* out, D a) { _mm256_storeu_pd(out, a); }
};

} // namespace

double
sumBrickRunAvx2(const BrickRun& run, double limit, int& taken)
{
    return sumBrickRunLanes<Avx2Lanes>(run, limit, taken);
}

} // namespace zeta
