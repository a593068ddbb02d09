/// @file brick_run_avx2.cpp
/// @brief sumBrickRun with 4 lanes of AVX2 (compiled with -mavx2 -mfma).

#include <immintrin.h>

#include "simd/brick_run_kernel.h"

namespace zeta {
namespace {

struct Avx2Lanes {
    using D = __m256d;
    using I = __m128i;
    using M = __m128i;  ///< all ones in a set lane
    static constexpr int N = 4;
    static D set1(double v) { return _mm256_set1_pd(v); }
    static I set1i(int v) { return _mm_set1_epi32(v); }
    static D iota() { return _mm256_setr_pd(0, 1, 2, 3); }
    static D add(D a, D b) { return _mm256_add_pd(a, b); }
    static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
    static D floor(D a) { return _mm256_floor_pd(a); }
    static I toInt(D a) { return _mm256_cvttpd_epi32(a); }
    static I addi(I a, I b) { return _mm_add_epi32(a, b); }
    static I subi(I a, I b) { return _mm_sub_epi32(a, b); }
    static I mullo(I a, I b) { return _mm_mullo_epi32(a, b); }
    static I maxi(I a, I b) { return _mm_max_epi32(a, b); }
    static I shift3(I a) { return _mm_srai_epi32(a, 3); }
    static I low3(I a) { return _mm_and_si128(a, _mm_set1_epi32(7)); }
    static M firstLanes(int m) { return _mm_cmpgt_epi32(_mm_set1_epi32(m), _mm_setr_epi32(0, 1, 2, 3)); }
    static M andMask(M a, M b) { return _mm_and_si128(a, b); }
    /// 0 <= a < b, for b >= 0: unsigned, by flipping the sign bits.
    static M below(I a, I b)
    {
        const I sign = _mm_set1_epi32(int(0x80000000u));
        return _mm_cmpgt_epi32(_mm_xor_si128(b, sign), _mm_xor_si128(a, sign));
    }
    /// table[at] where @a mask is set, -1 elsewhere.
    static I gatherInt(const int* table, I at, M mask)
    {
        return _mm_mask_i32gather_epi32(_mm_set1_epi32(-1), table, at, mask, 4);
    }
    static bool allNonNegative(I a, M mask)
    {
        return _mm_movemask_ps(_mm_castsi128_ps(_mm_and_si128(mask, _mm_cmpgt_epi32(_mm_setzero_si128(), a)))) == 0;
    }
    /// @brief The floats at base[at] and base[at + 1] of each lane, as doubles.
    /// @details Why one 8-byte load a lane and not vgatherdpd: on this project's AMD EPYC the
    /// gathers measured 14.0 (AVX-512) and 16.4 (AVX2) TSC cycles a sample, the loads 12.5 and
    /// 14.7 (BM_SumSamples_Simd); the brick numbers' gather stays (its loads measured 16.1).
    static void gatherPair(const float* base, I at, D& first, D& second)
    {
        alignas(16) int lane[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lane), at);
        auto pair = [&](int l) {
            double v;
            __builtin_memcpy(&v, base + lane[l], sizeof v);
            return v;
        };
        const __m256 pairs = _mm256_castpd_ps(_mm256_setr_pd(pair(0), pair(1), pair(2), pair(3)));
        const __m256 split = _mm256_permutevar8x32_ps(pairs, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7));
        first = _mm256_cvtps_pd(_mm256_castps256_ps128(split));
        second = _mm256_cvtps_pd(_mm256_extractf128_ps(split, 1));
    }
    /// a + (b - a) * f, as trilinearBlend forms it.
    static D lerp(D a, D b, D f) { return _mm256_fmadd_pd(_mm256_sub_pd(b, a), f, a); }
    static D zeroPast(D a, int m)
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

BrickRunSum
sumBrickRunAvx2(const BrickRun& run, double limit)
{
    return sumBrickRunLanes<Avx2Lanes>(run, limit);
}

} // namespace zeta
