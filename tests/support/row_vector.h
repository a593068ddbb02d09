#pragma once
/// @file row_vector.h
/// @brief A point through a row-major 4x4 matrix for row vectors, as the EXR camera
/// attributes (ImageCamera) hold them: the tests that check where a point projects.

#include <openvdb/openvdb.h>

#include <array>

namespace zeta::test {

/// [p, 1] M (homogeneous: divide x and y by [3] to project).
inline std::array<double, 4>
timesRow(const openvdb::Vec3d& p, const std::array<double, 16>& m)
{
    std::array<double, 4> out{};
    for (int k = 0; k < 4; ++k) out[k] = p[0] * m[k] + p[1] * m[4 + k] + p[2] * m[8 + k] + m[12 + k];
    return out;
}

} // namespace zeta::test
