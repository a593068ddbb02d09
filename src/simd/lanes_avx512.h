#pragma once
/// @file lanes_avx512.h
/// @brief The SIMD kernels' lanes type for AVX-512: 8 doubles, their floats and int32s.
/// Included by kernels_avx512.cpp alone (compiled for AVX-512); an unnamed namespace, so that
/// no other unit's copy can be merged with it.

#include <immintrin.h>

namespace zeta {
namespace {

struct Avx512Lanes {
    using D = __m512d;
    using F = __m256;  ///< one float a lane
    using I = __m256i;
    using M = __mmask8;
    static constexpr int N = 8;
    static D set1(double v) { return _mm512_set1_pd(v); }
    static I set1i(int v) { return _mm256_set1_epi32(v); }
    static D iota() { return _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7); }
    static D load(const double* p) { return _mm512_loadu_pd(p); }
    static D add(D a, D b) { return _mm512_add_pd(a, b); }
    static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
    static D div(D a, D b) { return _mm512_div_pd(a, b); }
    static D floor(D a) { return _mm512_roundscale_pd(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
    static I toInt(D a) { return _mm512_cvttpd_epi32(a); }
    static I addi(I a, I b) { return _mm256_add_epi32(a, b); }
    static I subi(I a, I b) { return _mm256_sub_epi32(a, b); }
    static I mullo(I a, I b) { return _mm256_mullo_epi32(a, b); }
    static I maxi(I a, I b) { return _mm256_max_epi32(a, b); }
    static I shift3(I a) { return _mm256_srai_epi32(a, 3); }
    static I low3(I a) { return _mm256_and_si256(a, _mm256_set1_epi32(7)); }
    static M firstLanes(int m) { return M((1u << m) - 1u); }
    static M andMask(M a, M b) { return M(a & b); }
    /// 0 <= a < b, for b >= 0.
    static M below(I a, I b) { return _mm256_cmplt_epu32_mask(a, b); }
    /// table[at] where @a mask is set, -1 elsewhere.
    static I gatherInt(const int* table, I at, M mask)
    {
        return _mm256_mmask_i32gather_epi32(_mm256_set1_epi32(-1), mask, at, table, 4);
    }
    static bool allNonNegative(I a, M mask) { return _mm256_mask_cmplt_epi32_mask(mask, a, _mm256_setzero_si256()) == 0; }

    // Lane sets as bits (lane l: bit l), for the shadow march's bookkeeping.
    static unsigned bits(M m) { return unsigned(m); }
    static M maskOf(unsigned bits) { return M(bits); }
    /// !(a <= b) per lane: true where either is NaN, as the scalar loops' tests read.
    static unsigned notLessEqual(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_NLE_UQ); }
    /// !(a < b) per lane.
    static unsigned notLess(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_NLT_UQ); }
    static D select(unsigned bits, D a, D b) { return _mm512_mask_blend_pd(M(bits), b, a); }
    static unsigned negative(I a) { return _mm256_cmplt_epi32_mask(a, _mm256_setzero_si256()); }
    static unsigned equal(I a, int v) { return _mm256_cmpeq_epi32_mask(a, _mm256_set1_epi32(v)); }

    /// @brief The floats at base[at] and base[at + 1] of each lane.
    /// @details Why one 8-byte load a lane and not vgatherdpd: on this project's AMD EPYC the
    /// gathers measured 14.0 (AVX-512) and 16.4 (AVX2) TSC cycles a sample, the loads 12.5 and
    /// 14.7 (BM_SumSamples_Simd); the brick numbers' gather stays (its loads measured 16.1).
    static void gatherPairFloat(const float* base, I at, F& first, F& second)
    {
        alignas(32) int lane[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(lane), at);
        auto pair = [&](int l) {
            double v;
            __builtin_memcpy(&v, base + lane[l], sizeof v);
            return v;
        };
        const __m512 pairs =
            _mm512_castpd_ps(_mm512_setr_pd(pair(0), pair(1), pair(2), pair(3), pair(4), pair(5), pair(6), pair(7)));
        const __m512 split =
            _mm512_permutexvar_ps(_mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15), pairs);
        first = _mm512_castps512_ps256(split);
        second = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(split), 1));
    }
    static void gatherPair(const float* base, I at, D& first, D& second)
    {
        F a, b;
        gatherPairFloat(base, at, a, b);
        first = _mm512_cvtps_pd(a);
        second = _mm512_cvtps_pd(b);
    }
    static D toDouble(F a) { return _mm512_cvtps_pd(a); }
    /// a + float((b - a) * w): BoxSampler's lerp, in float with a double weight.
    static F lerpFloat(F a, F b, D w)
    {
        return _mm256_add_ps(a, _mm512_cvtpd_ps(_mm512_mul_pd(_mm512_cvtps_pd(_mm256_sub_ps(b, a)), w)));
    }
    /// a + (b - a) * f, as trilinearBlend forms it.
    static D lerp(D a, D b, D f) { return _mm512_fmadd_pd(_mm512_sub_pd(b, a), f, a); }
    static D zeroPast(D a, int m) { return _mm512_maskz_mov_pd(firstLanes(m), a); }
    static double reduce(D a) { return _mm512_reduce_add_pd(a); }
    static void store(double* out, D a) { _mm512_storeu_pd(out, a); }

    // The emission kernel's table reads and scan.
    static D min(D a, D b) { return _mm512_min_pd(a, b); }
    static I mini(I a, I b) { return _mm256_min_epi32(a, b); }
    static D toDoubleI(I a) { return _mm512_cvtepi32_pd(a); }
    /// a > b per lane, false where either is NaN.
    static unsigned greater(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
    static D gatherDouble(const double* base, I at) { return _mm512_i32gather_pd(at, base, 8); }
    /// Lane l takes lane l - K's value; lanes below K take 1.
    template <int K>
    static D shiftIn(D a)
    {
        return _mm512_castsi512_pd(_mm512_alignr_epi64(_mm512_castpd_si512(a), _mm512_castpd_si512(set1(1.0)), 8 - K));
    }
    static D shiftInOne(D a) { return shiftIn<1>(a); }
    /// Lane l: the product of lanes 0 .. l.
    static D prefixProduct(D a)
    {
        a = mul(a, shiftIn<1>(a));
        a = mul(a, shiftIn<2>(a));
        return mul(a, shiftIn<4>(a));
    }
    static double lastLane(D a) { return _mm512_cvtsd_f64(_mm512_permutexvar_pd(_mm512_set1_epi64(7), a)); }
};

} // namespace
} // namespace zeta
