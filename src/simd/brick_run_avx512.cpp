/// @file brick_run_avx512.cpp
/// @brief sumBrickRun with 8 lanes of AVX-512 (compiled with -mavx512f -mavx512vl -mavx512dq -mfma).

#include <immintrin.h>

#include "simd/brick_run_kernel.h"

namespace zeta {
namespace {

struct Avx512Lanes {
    using D = __m512d;
    static constexpr int N = 8;
    static D set1(double v) { return _mm512_set1_pd(v); }
    static D iota() { return _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7); }
    static D add(D a, D b) { return _mm512_add_pd(a, b); }
    static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
    static D floor(D a) { return _mm512_roundscale_pd(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
    static D clamp(D a, D lo, D hi) { return _mm512_min_pd(_mm512_max_pd(a, lo), hi); }
    static __m256i index(D a) { return _mm512_cvttpd_epi32(a); }
    /// The floats at base[at] and base[at + 1] of each lane, as doubles.
    static void gatherPair(const float* base, __m256i at, D& first, D& second)
    {
        const __m512 pairs = _mm512_castpd_ps(_mm512_i32gather_pd(at, base, 4));
        const __m512 split = _mm512_permutexvar_ps(_mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15), pairs);
        first = _mm512_cvtps_pd(_mm512_castps512_ps256(split));
        second = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(split), 1)));
    }
    /// a + (b - a) * f, as trilinearBlend forms it.
    static D lerp(D a, D b, D f) { return _mm512_fmadd_pd(_mm512_sub_pd(b, a), f, a); }
    static D firstLanes(D a, int m) { return _mm512_maskz_mov_pd(__mmask8((1u << m) - 1u), a); }
    static double reduce(D a) { return _mm512_reduce_add_pd(a); }
    static void store(double* out, D a) { _mm512_storeu_pd(out, a); }
};

} // namespace

double
sumBrickRunAvx512(const BrickRun& run, double limit, int& taken)
{
    return sumBrickRunLanes<Avx512Lanes>(run, limit, taken);
}

} // namespace zeta
