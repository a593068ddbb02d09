#pragma once
/// @file brick_run_kernel.h
/// @brief The SIMD sum over a BrickRun, written once over a lanes type (AVX2: 4 doubles,
/// AVX-512: 8) that brick_run_avx2.cpp and brick_run_avx512.cpp each define.
///
/// Why an unnamed namespace in a header: each of the two translation units compiles this
/// template for its own instruction set, and neither copy may be merged with the other's by
/// the linker (an AVX-512 body chosen for an AVX2 machine would fault). Include it nowhere else.
///
/// Per iteration, N consecutive samples: their positions (as RayLattice::sampleTime forms
/// them), cells and fractions in vector registers; the eight corners as four gathers from the
/// brick at fixed offsets, each pair of +z neighbours one 8-byte element; trilinearBlend's seven lerps in double. The cell is clamped to the
/// block so a sample that rounding puts on the block's far face reads the brick's +1 layer
/// (the same value to rounding), and lanes past the run read inside the brick and are zeroed.

#include "simd/brick_run.h"

namespace zeta {
namespace {

template <typename L>
double
sumBrickRunLanes(const BrickRun& r, double limit, int& taken)
{
    using D = typename L::D;
    constexpr int N = L::N;
    // Brick strides (LeafBricks::offset): x slowest.
    constexpr int kX = 81, kY = 9;
    const D ox = L::set1(r.origin[0]), oy = L::set1(r.origin[1]), oz = L::set1(r.origin[2]);
    const D dx = L::set1(r.dir[0]), dy = L::set1(r.dir[1]), dz = L::set1(r.dir[2]);
    const D dt = L::set1(r.dt), offset = L::set1(r.offset), lane = L::iota();
    const D lo = L::set1(0.0), hi = L::set1(7.0), strideX = L::set1(kX), strideY = L::set1(kY);
    double sum = 0.0;
    for (int i = 0; i < r.n; i += N) {
        const int m = r.n - i < N ? r.n - i : N;  // not std::min: no library code in these units
        // The samples' times and positions.
        const D t = L::mul(L::add(L::add(L::set1(double(r.k0 + i)), lane), offset), dt);
        const D px = L::add(ox, L::mul(dx, t)), py = L::add(oy, L::mul(dy, t)), pz = L::add(oz, L::mul(dz, t));
        // Cells in the block and the fractions within them.
        const D cx = L::clamp(L::floor(px), lo, hi), cy = L::clamp(L::floor(py), lo, hi),
                cz = L::clamp(L::floor(pz), lo, hi);
        const D fx = L::sub(px, cx), fy = L::sub(py, cy), fz = L::sub(pz, cz);
        const auto at = L::index(L::add(L::add(L::mul(cx, strideX), L::mul(cy, strideY)), cz));
        // The corners v[dx + 2 dy + 4 dz], each +z pair adjacent in the brick and gathered as
        // one 8-byte load: (v0, v4), (v1, v5), (v2, v6), (v3, v7).
        D v0, v1, v2, v3, v4, v5, v6, v7;
        L::gatherPair(r.brick, at, v0, v4);
        L::gatherPair(r.brick + kX, at, v1, v5);
        L::gatherPair(r.brick + kY, at, v2, v6);
        L::gatherPair(r.brick + kX + kY, at, v3, v7);
        const D x00 = L::lerp(v0, v1, fx), x10 = L::lerp(v2, v3, fx);
        const D x01 = L::lerp(v4, v5, fx), x11 = L::lerp(v6, v7, fx);
        const D y0 = L::lerp(x00, x10, fy), y1 = L::lerp(x01, x11, fy);
        D density = L::lerp(y0, y1, fz);
        if (m < N) density = L::firstLanes(density, m);
        // The stop test: a chunk that may pass the limit is summed sample by sample.
        const double chunk = L::reduce(density);
        if (sum + chunk > limit) {
            double v[N];
            L::store(v, density);
            for (int l = 0; l < m; ++l) {
                sum += v[l];
                if (sum > limit) {
                    taken = i + l + 1;
                    return sum;
                }
            }
            continue;
        }
        sum += chunk;
    }
    taken = r.n;
    return sum;
}

} // namespace
} // namespace zeta
