#pragma once
/// @file samplers.h
/// @brief Nearest and trilinear reconstruction in index space, split into stencil fetch and
/// pure arithmetic, so the sparse tree and the dense copy compute bit-identical samples.

#include "core/convention.h"
#include "core/hot_inline.h"
#include "core/trilinear.h"

#include <openvdb/openvdb.h>

#include <cmath>

namespace zeta {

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

} // namespace zeta
