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

#include <openvdb/openvdb.h>

#include <cmath>

namespace zeta {

enum class SamplerKind { Nearest, Trilinear };

/// The voxel that owns index coordinate @a x under the nearest sampler.
/// @details Why not floor(x + 1/2): for the double just below 1/2 the sum rounds up to 1.
/// x - floor(x) is exact, so comparing it with 1/2 puts the boundary exactly at i + 1/2.
inline int
nearestIndex(double x)
{
    const double f = std::floor(x);
    return int(f) + (x - f >= 0.5 ? 1 : 0);
}

/// The voxel that owns index point @a p under the nearest sampler.
inline openvdb::Coord
nearestVoxel(const openvdb::Vec3d& p)
{
    return openvdb::Coord(nearestIndex(p[0]), nearestIndex(p[1]), nearestIndex(p[2]));
}

/// The lower corner of the trilinear cell holding index point @a p: floor(p).
inline openvdb::Coord
trilinearCell(const openvdb::Vec3d& p)
{
    return openvdb::Coord(int(std::floor(p[0])), int(std::floor(p[1])), int(std::floor(p[2])));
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

} // namespace zeta
