#pragma once
/// @file brick_run_kernel.h
/// @brief The SIMD sum over a BrickRun, written once over a lanes type (AVX2: 4 doubles,
/// AVX-512: 8) that lanes_avx2.h and lanes_avx512.h define, for kernels_avx2.cpp and
/// kernels_avx512.cpp.
///
/// Why an unnamed namespace in a header: each of the two translation units compiles this
/// template for its own instruction set, and neither copy may be merged with the other's by
/// the linker (an AVX-512 body chosen for an AVX2 machine would fault). Include it nowhere else.
///
/// Per iteration, N consecutive samples: their positions (as RayLattice::sampleTime forms
/// them), cells (trilinearCell's floor) and fractions in vector registers; each lane's block
/// from the cell, its brick from the table (one gather), the eight corners as four gathers
/// of +z pairs at fixed offsets in the brick, and trilinearBlend's seven lerps in double. A
/// group with a lane outside the table or on an unfilled brick ends the run, blocked.

#include "simd/brick_run.h"

namespace zeta {
namespace {

template <typename L>
BrickRunSum
sumBrickRunLanes(const BrickRun& r, double limit)
{
    using D = typename L::D;
    using I = typename L::I;
    constexpr int N = L::N;
    // Brick strides (LeafBricks::offset): x slowest.
    constexpr int kX = 81, kY = 9, kBrickVoxels = 729;
    const BrickTable& table = r.table;
    const D ex = L::set1(r.entry[0]), ey = L::set1(r.entry[1]), ez = L::set1(r.entry[2]);
    const D dx = L::set1(r.dir[0]), dy = L::set1(r.dir[1]), dz = L::set1(r.dir[2]);
    const D dt = L::set1(r.dt), offset = L::set1(r.offset), lane = L::iota();
    const I ox = L::set1i(table.origin[0]), oy = L::set1i(table.origin[1]), oz = L::set1i(table.origin[2]);
    const I nx = L::set1i(table.dim[0]), ny = L::set1i(table.dim[1]), nz = L::set1i(table.dim[2]);
    const I strideX = L::set1i(kX), strideY = L::set1i(kY), brickSize = L::set1i(kBrickVoxels);
    BrickRunSum out;
    for (int i = 0; i < r.n; i += N) {
        const int m = r.n - i < N ? r.n - i : N;  // not std::min: no library code in these units
        // The samples' times and positions, cells and fractions.
        const D t = L::mul(L::add(L::add(L::set1(double(r.k0 + i)), lane), offset), dt);
        const D px = L::add(ex, L::mul(dx, t)), py = L::add(ey, L::mul(dy, t)), pz = L::add(ez, L::mul(dz, t));
        const D fx0 = L::floor(px), fy0 = L::floor(py), fz0 = L::floor(pz);
        const D fx = L::sub(px, fx0), fy = L::sub(py, fy0), fz = L::sub(pz, fz0);
        const I cx = L::toInt(fx0), cy = L::toInt(fy0), cz = L::toInt(fz0);
        // Each lane's block in the table, and its brick.
        const I bx = L::subi(L::shift3(cx), ox), by = L::subi(L::shift3(cy), oy), bz = L::subi(L::shift3(cz), oz);
        const auto inside = L::andMask(L::firstLanes(m), L::andMask(L::below(bx, nx), L::andMask(L::below(by, ny), L::below(bz, nz))));
        const I slot = L::addi(L::mullo(L::addi(L::mullo(bx, ny), by), nz), bz);
        const I brick = L::gatherInt(table.entries, slot, inside);
        if (!L::allNonNegative(brick, L::firstLanes(m))) {
            out.blocked = true;
            return out;
        }
        // Lanes past the run read brick 0: in bounds, and zeroed below.
        const I at = L::addi(L::mullo(L::maxi(brick, L::set1i(0)), brickSize),
                             L::addi(L::addi(L::mullo(L::low3(cx), strideX), L::mullo(L::low3(cy), strideY)), L::low3(cz)));
        // The corners v[dx + 2 dy + 4 dz], each +z pair adjacent in the brick and gathered as
        // one 8-byte element: (v0, v4), (v1, v5), (v2, v6), (v3, v7).
        D v0, v1, v2, v3, v4, v5, v6, v7;
        L::gatherPair(table.bricks, at, v0, v4);
        L::gatherPair(table.bricks + kX, at, v1, v5);
        L::gatherPair(table.bricks + kY, at, v2, v6);
        L::gatherPair(table.bricks + kX + kY, at, v3, v7);
        const D x00 = L::lerp(v0, v1, fx), x10 = L::lerp(v2, v3, fx);
        const D x01 = L::lerp(v4, v5, fx), x11 = L::lerp(v6, v7, fx);
        const D y0 = L::lerp(x00, x10, fy), y1 = L::lerp(x01, x11, fy);
        D density = L::lerp(y0, y1, fz);
        if (m < N) density = L::zeroPast(density, m);
        // The stop test: a group that may pass the limit is summed sample by sample.
        const double group = L::reduce(density);
        if (out.sum + group > limit) {
            double v[N];
            L::store(v, density);
            for (int l = 0; l < m; ++l) {
                out.sum += v[l];
                if (out.sum > limit) {
                    out.taken = i + l + 1;
                    return out;
                }
            }
        } else {
            out.sum += group;
        }
        out.taken = i + m;
    }
    return out;
}

} // namespace
} // namespace zeta
