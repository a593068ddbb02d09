#pragma once
/// @file brick_lanes.h
/// @brief The leaf bricks' table addressed a lane at a time: the table slot of each lane's
/// block, and the offset of its cell's first corner in its brick. Shared by the stencils of
/// trilinear_lanes.h and box_sample_lanes.h; include it only from those (why an unnamed
/// namespace: see brick_run_kernel.h).

#include "core/hot_inline.h"
#include "simd/brick_run.h"

namespace zeta {
namespace {

/// Brick strides (LeafBricks::offset): x slowest.
constexpr int kBrickStrideX = 81, kBrickStrideY = 9, kBrickVoxels = 729;

/// @brief The table slots of cells (cx, cy, cz)'s blocks; @a inside: the lanes of @a lanes
/// whose block lies in the table (the slot of any other lane is not to be read).
template <typename L>
ZETA_HOT_INLINE typename L::I
brickSlots(const BrickTable& table, typename L::I cx, typename L::I cy, typename L::I cz, typename L::M lanes,
           typename L::M& inside)
{
    using I = typename L::I;
    const I bx = L::subi(L::shift3(cx), L::set1i(table.origin[0]));
    const I by = L::subi(L::shift3(cy), L::set1i(table.origin[1]));
    const I bz = L::subi(L::shift3(cz), L::set1i(table.origin[2]));
    const I ny = L::set1i(table.dim[1]), nz = L::set1i(table.dim[2]);
    inside = L::andMask(lanes, L::andMask(L::below(bx, L::set1i(table.dim[0])),
                                          L::andMask(L::below(by, ny), L::below(bz, nz))));
    return L::addi(L::mullo(L::addi(L::mullo(bx, ny), by), nz), bz);
}

/// @brief Where cell (cx, cy, cz)'s first corner lies in brick @a entry, in floats from the
/// bricks' start (a negative entry reads brick 0, in bounds, for the caller to drop).
template <typename L>
ZETA_HOT_INLINE typename L::I
cornerOffsets(typename L::I entry, typename L::I cx, typename L::I cy, typename L::I cz)
{
    return L::addi(L::mullo(L::maxi(entry, L::set1i(0)), L::set1i(kBrickVoxels)),
                   L::addi(L::addi(L::mullo(L::low3(cx), L::set1i(kBrickStrideX)),
                                   L::mullo(L::low3(cy), L::set1i(kBrickStrideY))),
                           L::low3(cz)));
}

} // namespace
} // namespace zeta
