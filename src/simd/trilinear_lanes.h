#pragma once
/// @file trilinear_lanes.h
/// @brief TrilinearSampler<BrickVoxels> on the leaf bricks' table, a point a lane: the steps
/// the zeta model's SIMD kernels share (brick_run_kernel.h, emission_run_kernel.h). Include
/// it only from those (why an unnamed namespace: see brick_run_kernel.h).

#include "core/hot_inline.h"
#include "simd/brick_lanes.h"
#include "simd/brick_run.h"

namespace zeta {
namespace {

/// The lanes' points as trilinearCell splits them: cells (the floor) and fractions.
template <typename L>
struct TrilinearCells {
    typename L::D fx, fy, fz;  ///< p - cell, per axis
    typename L::I cx, cy, cz;  ///< the cells
};

/// The cells of points (px, py, pz).
template <typename L>
ZETA_HOT_INLINE TrilinearCells<L>
trilinearCells(typename L::D px, typename L::D py, typename L::D pz)
{
    using D = typename L::D;
    const D x0 = L::floor(px), y0 = L::floor(py), z0 = L::floor(pz);
    return {L::sub(px, x0), L::sub(py, y0), L::sub(pz, z0), L::toInt(x0), L::toInt(y0), L::toInt(z0)};
}

/// @brief The brick numbers of the cells' blocks in @a table, for the lanes of @a lanes:
/// -1 for a lane whose block lies outside the table (or past @a lanes), the entry elsewhere
/// (negative: no filled brick).
template <typename L>
ZETA_HOT_INLINE typename L::I
brickEntries(const BrickTable& table, const TrilinearCells<L>& c, typename L::M lanes)
{
    typename L::M inside;
    const typename L::I slot = brickSlots<L>(table, c.cx, c.cy, c.cz, lanes, inside);
    return L::gatherInt(table.entries, slot, inside);
}

/// @brief trilinearBlend of the cells' corners in brick @a entry, in double (lanes with a
/// negative entry read brick 0, in bounds, for the caller to drop).
template <typename L>
ZETA_HOT_INLINE typename L::D
trilinearLanes(const BrickTable& table, const TrilinearCells<L>& c, typename L::I entry)
{
    using D = typename L::D;
    const typename L::I at = cornerOffsets<L>(entry, c.cx, c.cy, c.cz);
    // The corners v[dx + 2 dy + 4 dz], each +z pair adjacent in the brick and gathered as one
    // 8-byte element: (v0, v4), (v1, v5), (v2, v6), (v3, v7).
    D v0, v1, v2, v3, v4, v5, v6, v7;
    L::gatherPair(table.bricks, at, v0, v4);
    L::gatherPair(table.bricks + kBrickStrideX, at, v1, v5);
    L::gatherPair(table.bricks + kBrickStrideY, at, v2, v6);
    L::gatherPair(table.bricks + kBrickStrideX + kBrickStrideY, at, v3, v7);
    const D x00 = L::lerp(v0, v1, c.fx), x10 = L::lerp(v2, v3, c.fx);
    const D x01 = L::lerp(v4, v5, c.fx), x11 = L::lerp(v6, v7, c.fx);
    const D y0 = L::lerp(x00, x10, c.fy), y1 = L::lerp(x01, x11, c.fy);
    return L::lerp(y0, y1, c.fz);
}

} // namespace
} // namespace zeta
