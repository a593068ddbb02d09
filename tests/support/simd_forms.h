#pragma once
/// @file simd_forms.h
/// @brief The SIMD forms this CPU runs, for the tests that hold each to the scalar path.

#include "simd/simd_level.h"

#include <vector>

namespace zeta::test {

/// AVX2 and AVX-512, those simdSupported says this CPU runs.
inline std::vector<SimdMode>
simdFormsOfThisCpu()
{
    std::vector<SimdMode> forms;
    for (const SimdMode m : {SimdMode::Avx2, SimdMode::Avx512}) {
        if (simdSupported(m)) forms.push_back(m);
    }
    return forms;
}

} // namespace zeta::test
