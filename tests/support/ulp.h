#pragma once
/// @file ulp.h
/// @brief The doubles either side of a boundary, for tests that pin half-open intervals.

#include <cmath>
#include <limits>

namespace zeta::test {

/// The largest double below @a x: the last point before a boundary at x.
inline double
below(double x)
{
    return std::nextafter(x, -std::numeric_limits<double>::infinity());
}

/// The smallest double above @a x.
inline double
above(double x)
{
    return std::nextafter(x, std::numeric_limits<double>::infinity());
}

} // namespace zeta::test
