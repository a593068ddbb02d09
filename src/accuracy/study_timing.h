#pragma once
/// @file study_timing.h
/// @brief How the studies time their runs: the median of a run's renders, and how many.

#include <algorithm>
#include <vector>

namespace zeta {

/// Most renders one run of a study may be timed over (a slip like --repeats 3000 would take hours).
constexpr int kMaxStudyRepeats = 1000;

/// The median of @a v (not empty).
inline double
median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace zeta
