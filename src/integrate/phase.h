#pragma once
/// @file phase.h
/// @brief The Henyey-Greenstein phase function, and drawing directions from it.

#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <numbers>

namespace zeta {

/// @brief p(cos theta) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2)), per steradian;
/// it integrates to 1 over the sphere, and g = 0 is isotropic (1 / 4 pi).
/// @param cosTheta cosine between the light's direction of travel and the scattered
///        direction; for a camera ray of direction d and the unit vector l toward the light
///        that is dot(l, d): g > 0 scatters forward, lighting a volume seen against its light.
inline double
henyeyGreenstein(double g, double cosTheta)
{
    const double denom = 1.0 + g * g - 2.0 * g * cosTheta;
    return (1.0 - g * g) / (4.0 * std::numbers::pi * denom * std::sqrt(denom));
}

/// @brief A unit direction d' drawn with density henyeyGreenstein(g, dot(d, d')) around the
/// unit @a d (a path traced from the camera continues along d', light coming back along it),
/// from two uniforms in [0, 1).
/// @details The inverse of the HG cosine's distribution; below kIsotropicG the closed form loses
/// its digits to the division by g, and the isotropic draw is within 1e-6 of it.
ZETA_HOT_INLINE openvdb::Vec3d
sampleHenyeyGreenstein(double g, const openvdb::Vec3d& d, double u1, double u2)
{
    constexpr double kIsotropicG = 1e-6;
    double cosTheta;
    if (std::abs(g) < kIsotropicG) {
        cosTheta = 1.0 - 2.0 * u1;
    } else {
        const double s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u1);
        cosTheta = std::clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
    }
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
    const double phi = 2.0 * std::numbers::pi * u2;
    // An orthonormal basis around d (Duff et al. 2017: branch-free, continuous but at one sign).
    const double sign = std::copysign(1.0, d[2]);
    const double a = -1.0 / (sign + d[2]), b = d[0] * d[1] * a;
    const openvdb::Vec3d t1(1.0 + sign * d[0] * d[0] * a, sign * b, -sign * d[0]);
    const openvdb::Vec3d t2(b, sign + d[1] * d[1] * a, -d[1]);
    return t1 * (sinTheta * std::cos(phi)) + t2 * (sinTheta * std::sin(phi)) + d * cosTheta;
}

} // namespace zeta
