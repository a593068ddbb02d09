#pragma once
/// @file trilinear.h
/// @brief Trilinear interpolation: the blend of a cell's eight corners, and a vec3 grid read
/// through it (a colour, a velocity).

#include "core/convention.h"
#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

namespace zeta {

/// The arithmetic of trilinear interpolation: v[dx + 2*dy + 4*dz] are the values at the
/// cell corners, f the position inside the cell in [0,1)^3.
ZETA_HOT_INLINE double
trilinearBlend(const float v[8], const openvdb::Vec3d& f)
{
    const double x00 = v[0] + (double(v[1]) - v[0]) * f[0];
    const double x10 = v[2] + (double(v[3]) - v[2]) * f[0];
    const double x01 = v[4] + (double(v[5]) - v[4]) * f[0];
    const double x11 = v[6] + (double(v[7]) - v[6]) * f[0];
    const double y0 = x00 + (x10 - x00) * f[1];
    const double y1 = x01 + (x11 - x01) * f[1];
    return y0 + (y1 - y0) * f[2];
}

/// @brief Trilinear reconstruction of a vec3 grid (a colour, a velocity), channel by channel,
/// read through the tree whatever the density's path: it tints or moves, it does not decide a walk.
class Vec3Sampler {
public:
    explicit Vec3Sampler(const openvdb::Vec3STree& tree) : mAccessor(tree) {}

    /// Value at index-space point p.
    openvdb::Vec3d operator()(const openvdb::Vec3d& p)
    {
        const openvdb::Coord c = trilinearCell(p);
        float v[3][8];
        for (int k = 0; k < 8; ++k) {
            const openvdb::Vec3s s = mAccessor.getValue(c.offsetBy(k & 1, (k >> 1) & 1, (k >> 2) & 1));
            for (int ch = 0; ch < 3; ++ch) v[ch][k] = s[ch];
        }
        const openvdb::Vec3d f = p - c.asVec3d();
        return openvdb::Vec3d(trilinearBlend(v[0], f), trilinearBlend(v[1], f), trilinearBlend(v[2], f));
    }

private:
    openvdb::tree::ValueAccessor<const openvdb::Vec3STree> mAccessor;
};

} // namespace zeta
