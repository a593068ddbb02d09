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
#include "simd/trilinear_lanes.h"

namespace zeta {
namespace {

template <typename L>
BrickRunSum
sumBrickRunLanes(const BrickRun& r, double limit)
{
    using D = typename L::D;
    using I = typename L::I;
    constexpr int N = L::N;
    const D ex = L::set1(r.entry[0]), ey = L::set1(r.entry[1]), ez = L::set1(r.entry[2]);
    const D dx = L::set1(r.dir[0]), dy = L::set1(r.dir[1]), dz = L::set1(r.dir[2]);
    const D dt = L::set1(r.dt), offset = L::set1(r.offset), lane = L::iota();
    BrickRunSum out;
    for (int i = 0; i < r.n; i += N) {
        const int m = r.n - i < N ? r.n - i : N;  // not std::min: no library code in these units
        // The samples' times and positions, as RayLattice::sampleTime forms them.
        const D t = L::mul(L::add(L::add(L::set1(double(r.k0 + i)), lane), offset), dt);
        const TrilinearCells<L> cells =
            trilinearCells<L>(L::add(ex, L::mul(dx, t)), L::add(ey, L::mul(dy, t)), L::add(ez, L::mul(dz, t)));
        const I brick = brickEntries<L>(r.table, cells, L::firstLanes(m));
        if (!L::allNonNegative(brick, L::firstLanes(m))) {
            out.blocked = true;
            return out;
        }
        D density = trilinearLanes<L>(r.table, cells, brick);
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
