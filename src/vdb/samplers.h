#pragma once
/// @file samplers.h
/// @brief Nearest and trilinear reconstruction in index space, split into stencil fetch and
/// pure arithmetic, so the sparse tree and the dense copy compute bit-identical samples.

#include "core/convention.h"
#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <cmath>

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

/// Stencil fetch, one voxel at a time: the eight corners of the cell [c, c+1) of any voxel
/// source with value(Coord), as v[dx + 2*dy + 4*dz].
template <typename SourceT>
void
cornerValues(SourceT& source, const openvdb::Coord& c, float v[8])
{
    for (int k = 0; k < 8; ++k) v[k] = source.value(c.offsetBy(k & 1, (k >> 1) & 1, (k >> 2) & 1));
}

/// @brief Trilinear reconstruction over any voxel source with value(Coord) and
/// stencil(Coord, float[8]) (the corners of a cell, as cornerValues gives them).
template <typename SourceT>
class TrilinearSampler {
public:
    static constexpr SamplerKind kind = SamplerKind::Trilinear;
    explicit TrilinearSampler(SourceT source) : mSource(std::move(source)) {}

    /// Density at index-space point p.
    ZETA_HOT_INLINE double operator()(const openvdb::Vec3d& p)
    {
        const openvdb::Coord c = trilinearCell(p);
        float v[8];
        mSource.stencil(c, v);
        return trilinearBlend(v, p - c.asVec3d());
    }

private:
    SourceT mSource;
};

/// @brief Nearest-voxel reconstruction: voxel i owns [i-1/2, i+1/2).
template <typename SourceT>
class NearestSampler {
public:
    static constexpr SamplerKind kind = SamplerKind::Nearest;
    explicit NearestSampler(SourceT source) : mSource(std::move(source)) {}

    ZETA_HOT_INLINE double operator()(const openvdb::Vec3d& p) { return mSource.value(nearestVoxel(p)); }

private:
    SourceT mSource;
};

/// @brief Trilinear reconstruction of a vec3 grid (a colour), channel by channel, read
/// through the tree whatever the density's path: it tints, it does not decide a walk.
class ColorSampler {
public:
    explicit ColorSampler(const openvdb::Vec3STree& tree) : mAccessor(tree) {}

    /// Colour at index-space point p.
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
