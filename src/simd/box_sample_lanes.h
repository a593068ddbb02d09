#pragma once
/// @file box_sample_lanes.h
/// @brief OpenVDB's BoxSampler on the leaf bricks, a point a lane: the steps the vdb_render
/// model's SIMD kernels share (shadow_rays_kernel.h, box_samples_kernel.h). Include it only
/// from those (why an unnamed namespace: see brick_run_kernel.h).

#include "core/hot_inline.h"
#include "simd/brick_lanes.h"
#include "simd/brick_run.h"

namespace zeta {
namespace {

/// The lanes' points in the table: cells (trilinearCell's floor), fractions and table slots.
template <typename L>
struct BoxCells {
    typename L::D u, v, w;       ///< p - cell, per axis
    typename L::I cx, cy, cz;    ///< the cells
    typename L::I slot;          ///< the cells' blocks' table entries (where inside)
    typename L::M inside;        ///< lanes of @a lanes whose block lies in the table
};

/// The cells of points (px, py, pz), for the lanes of @a lanes.
template <typename L>
ZETA_HOT_INLINE BoxCells<L>
boxCells(const BrickTable& table, typename L::D px, typename L::D py, typename L::D pz, typename L::M lanes)
{
    using D = typename L::D;
    BoxCells<L> c;
    const D fx0 = L::floor(px), fy0 = L::floor(py), fz0 = L::floor(pz);
    c.u = L::sub(px, fx0);
    c.v = L::sub(py, fy0);
    c.w = L::sub(pz, fz0);
    c.cx = L::toInt(fx0);
    c.cy = L::toInt(fy0);
    c.cz = L::toInt(fz0);
    c.slot = brickSlots<L>(table, c.cx, c.cy, c.cz, lanes, c.inside);
    return c;
}

/// @brief BoxSampler::trilinearInterpolation of the cells' corners in brick @a entry (lanes
/// with a negative entry read brick 0, in bounds, for the caller to drop): z, then y, then x,
/// each lerp in float with a double weight, as OpenVDB forms it.
template <typename L>
ZETA_HOT_INLINE typename L::D
boxSample(const BrickTable& table, const BoxCells<L>& c, typename L::I entry)
{
    using F = typename L::F;
    const typename L::I at = cornerOffsets<L>(entry, c.cx, c.cy, c.cz);
    // The corners as +z pairs, (v0, v4), (v1, v5), (v2, v6), (v3, v7).
    F v0, v1, v2, v3, v4, v5, v6, v7;
    L::gatherPairFloat(table.bricks, at, v0, v4);
    L::gatherPairFloat(table.bricks + kBrickStrideX, at, v1, v5);
    L::gatherPairFloat(table.bricks + kBrickStrideY, at, v2, v6);
    L::gatherPairFloat(table.bricks + kBrickStrideX + kBrickStrideY, at, v3, v7);
    const F y0 = L::lerpFloat(L::lerpFloat(v0, v4, c.w), L::lerpFloat(v2, v6, c.w), c.v);
    const F y1 = L::lerpFloat(L::lerpFloat(v1, v5, c.w), L::lerpFloat(v3, v7, c.w), c.v);
    return L::toDouble(L::lerpFloat(y0, y1, c.u));
}

} // namespace
} // namespace zeta
