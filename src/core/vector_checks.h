#pragma once
/// @file vector_checks.h
/// @brief The component-wise checks that validation applies to a vector setting.

#include <openvdb/openvdb.h>

#include <cmath>

namespace zeta {

/// Every component finite.
inline bool
isFinite(const openvdb::Vec3d& v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

/// Every component finite and >= 0 (a NaN fails: its comparisons are false).
inline bool
isFiniteNonNegative(const openvdb::Vec3d& v)
{
    return isFinite(v) && v[0] >= 0.0 && v[1] >= 0.0 && v[2] >= 0.0;
}

} // namespace zeta
