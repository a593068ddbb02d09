#pragma once
/// @file convention.h
/// @brief The one numerical convention of zeta: where voxel values sit in index space.
///
/// Voxel values sit at integer index points (OpenVDB's vertex-centred convention).
/// - The nearest sampler gives voxel i the half-open interval [i-1/2, i+1/2) on each axis.
/// - The trilinear sampler interpolates on cells [i, i+1), between the values at i and i+1.
/// So a value-carrying voxel v influences nearest samples in [v-1/2, v+1/2) and trilinear
/// samples in the open box (v-1, v+1). Everything that walks spans, builds a dense copy or
/// clips rays to the volume derives its boxes from the functions below, never on its own.

#include "core/hot_inline.h"
#include "zeta/options.h"

#include <openvdb/openvdb.h>

#include <cmath>

namespace zeta {

/// @brief floor(x) as an int, for x within int's range (index coordinates always are).
/// @details Why not int(std::floor(x)): on baseline x86-64 (no SSE4.1 round) std::floor
/// expands to a dozen instructions per axis, a third of a brick sample's cost. Truncation
/// rounds toward zero, so step down once for a negative non-integer.
ZETA_HOT_INLINE int
floorToInt(double x)
{
    const int i = int(x);
    return i - (x < double(i) ? 1 : 0);
}

/// The voxel that owns index coordinate @a x under the nearest sampler.
/// @details Why not floor(x + 1/2): for the double just below 1/2 the sum rounds up to 1.
/// x - floor(x) is exact, so comparing it with 1/2 puts the boundary exactly at i + 1/2.
ZETA_HOT_INLINE int
nearestIndex(double x)
{
    const int i = floorToInt(x);
    return i + (x - double(i) >= 0.5 ? 1 : 0);
}

/// The voxel that owns index point @a p under the nearest sampler.
ZETA_HOT_INLINE openvdb::Coord
nearestVoxel(const openvdb::Vec3d& p)
{
    return openvdb::Coord(nearestIndex(p[0]), nearestIndex(p[1]), nearestIndex(p[2]));
}

/// The lower corner of the trilinear cell holding index point @a p: floor(p).
ZETA_HOT_INLINE openvdb::Coord
trilinearCell(const openvdb::Vec3d& p)
{
    return openvdb::Coord(floorToInt(p[0]), floorToInt(p[1]), floorToInt(p[2]));
}

/// How many voxels around a value-carrying voxel a sampler reads: 0 nearest, 1 trilinear.
/// This is the dilation of the span topology.
constexpr int
filterRadius(SamplerKind kind)
{
    return kind == SamplerKind::Trilinear ? 1 : 0;
}

/// The shift added to index positions before the leaf-level span walk.
/// @details OpenVDB's DDA gives a leaf the box [origin, origin+8). Under the nearest
/// convention the leaf's voxels own [origin-1/2, origin+7.5), so the walk runs on the
/// ray shifted by +1/2, where ownership and leaf boxes coincide exactly. Trilinear
/// needs no shift: its one-voxel dilation already covers the half-open fringe.
constexpr double
spanWalkShift(SamplerKind kind)
{
    return kind == SamplerKind::Nearest ? 0.5 : 0.0;
}

/// The continuous index-space box outside which a sampler reads only background, given
/// the inclusive bounding box of the value-carrying voxels.
inline openvdb::BBoxd
supportBox(const openvdb::CoordBBox& voxels, SamplerKind kind)
{
    const double pad = kind == SamplerKind::Trilinear ? 1.0 : 0.5;
    return openvdb::BBoxd(voxels.min().asVec3d() - openvdb::Vec3d(pad),
                          voxels.max().asVec3d() + openvdb::Vec3d(pad));
}

/// @brief Where a table of values at voxel centres (the shadow cache's and map's D) is read:
/// the support box, less the nearest box's half-voxel fringe, whose outer face belongs to the
/// empty voxel beyond (a point there reads the value voxels' centres instead).
inline openvdb::BBoxd
valueCentreBox(const openvdb::BBoxd& support, SamplerKind kind)
{
    if (kind == SamplerKind::Trilinear) return support;
    return openvdb::BBoxd(support.min() + openvdb::Vec3d(0.5), support.max() - openvdb::Vec3d(0.5));
}

} // namespace zeta
