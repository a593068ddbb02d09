#pragma once
/// @file lanes_avx2.h
/// @brief The SIMD kernels' lanes type for AVX2: 4 doubles, their floats and int32s.
/// Included by kernels_avx2.cpp alone (compiled for AVX2 and FMA); an unnamed namespace, so
/// that no other unit's copy can be merged with it.

#include <immintrin.h>

namespace zeta {
namespace {

struct Avx2Lanes {
    using D = __m256d;
    using F = __m128;  ///< one float a lane
    using I = __m128i;
    using M = __m128i;  ///< all ones in a set lane
    static constexpr int N = 4;
    static D set1(double v) { return _mm256_set1_pd(v); }
    static I set1i(int v) { return _mm_set1_epi32(v); }
    static D iota() { return _mm256_setr_pd(0, 1, 2, 3); }
    static D load(const double* p) { return _mm256_loadu_pd(p); }
    static D add(D a, D b) { return _mm256_add_pd(a, b); }
    static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
    static D div(D a, D b) { return _mm256_div_pd(a, b); }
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

    // Lane sets as bits (lane l: bit l), for the shadow march's bookkeeping.
    static unsigned bits(M m) { return unsigned(_mm_movemask_ps(_mm_castsi128_ps(m))); }
    static M maskOf(unsigned bits)
    {
        const I bit = _mm_setr_epi32(1, 2, 4, 8);
        return _mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(int(bits)), bit), bit);
    }
    /// !(a <= b) per lane: true where either is NaN, as the scalar loops' tests read.
    static unsigned notLessEqual(D a, D b) { return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_NLE_UQ))); }
    /// !(a < b) per lane.
    static unsigned notLess(D a, D b) { return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_NLT_UQ))); }
    static D select(unsigned bits, D a, D b)
    {
        const __m256i bit = _mm256_setr_epi64x(1, 2, 4, 8);
        const __m256i m = _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(bits), bit), bit);
        return _mm256_blendv_pd(b, a, _mm256_castsi256_pd(m));
    }
    static unsigned negative(I a) { return unsigned(_mm_movemask_ps(_mm_castsi128_ps(a))); }
    static unsigned equal(I a, int v) { return bits(_mm_cmpeq_epi32(a, _mm_set1_epi32(v))); }

    /// @brief The floats at base[at] and base[at + 1] of each lane.
    /// @details Why one 8-byte load a lane and not vgatherdpd: on this project's AMD EPYC the
    /// gathers measured 14.0 (AVX-512) and 16.4 (AVX2) TSC cycles a sample, the loads 12.5 and
    /// 14.7 (BM_SumSamples_Simd); the brick numbers' gather stays (its loads measured 16.1).
    static void gatherPairFloat(const float* base, I at, F& first, F& second)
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
        first = _mm256_castps256_ps128(split);
        second = _mm256_extractf128_ps(split, 1);
    }
    static void gatherPair(const float* base, I at, D& first, D& second)
    {
        F a, b;
        gatherPairFloat(base, at, a, b);
        first = _mm256_cvtps_pd(a);
        second = _mm256_cvtps_pd(b);
    }
    static D toDouble(F a) { return _mm256_cvtps_pd(a); }
    /// a + float((b - a) * w): BoxSampler's lerp, in float with a double weight.
    static F lerpFloat(F a, F b, D w)
    {
        return _mm_add_ps(a, _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtps_pd(_mm_sub_ps(b, a)), w)));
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

    // The emission kernel's table reads and scan.
    static D min(D a, D b) { return _mm256_min_pd(a, b); }
    static I mini(I a, I b) { return _mm_min_epi32(a, b); }
    static D toDoubleI(I a) { return _mm256_cvtepi32_pd(a); }
    /// a > b per lane, false where either is NaN.
    static unsigned greater(D a, D b) { return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_GT_OQ))); }
    static D gatherDouble(const double* base, I at) { return _mm256_i32gather_pd(base, at, 8); }
    /// Lane l takes lane l - 1's value; lane 0 takes 1.
    static D shiftInOne(D a) { return _mm256_blend_pd(_mm256_permute4x64_pd(a, 0x90), set1(1.0), 1); }
    /// Lane l: the product of lanes 0 .. l.
    static D prefixProduct(D a)
    {
        a = mul(a, shiftInOne(a));
        return mul(a, _mm256_permute2f128_pd(a, set1(1.0), 0x02));  // lanes 2, 3 times lanes 0, 1
    }
    static double lastLane(D a) { return _mm256_cvtsd_f64(_mm256_permute4x64_pd(a, 0xFF)); }
};

} // namespace
} // namespace zeta
