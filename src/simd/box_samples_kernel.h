#pragma once
/// @file box_samples_kernel.h
/// @brief The BoxSampler values of box_samples.h, written once over a lanes type
/// (lanes_avx2.h, lanes_avx512.h) for kernels_avx2.cpp and kernels_avx512.cpp. Include it
/// nowhere else (why an unnamed namespace: see brick_run_kernel.h).

#include "simd/box_sample_lanes.h"
#include "simd/box_samples.h"

namespace zeta {
namespace {

template <typename L>
int
sampleBoxPointsLanes(const BoxSamplePoints& p, double* out)
{
    using D = typename L::D;
    using I = typename L::I;
    constexpr int N = L::N;
    const D ex = L::set1(p.eye[0]), ey = L::set1(p.eye[1]), ez = L::set1(p.eye[2]);
    const D dx = L::set1(p.dir[0]), dy = L::set1(p.dir[1]), dz = L::set1(p.dir[2]);
    double t[N];
    for (int i = 0; i < p.n; i += N) {
        const int m = p.n - i < N ? p.n - i : N;  // not std::min: no library code in these units
        // Lanes past the points sit at the last one. Why full groups load the times in place:
        // a vector load of scalars stored just before cannot take them from the store buffer
        // and waits for them to reach the cache (measured: a tenth of this kernel's time).
        const double* times = p.t + i;
        if (m < N) {
            for (int l = 0; l < N; ++l) t[l] = p.t[i + (l < m ? l : m - 1)];
            times = t;
        }
        const D time = L::load(times);
        const D px = L::add(ex, L::mul(dx, time)), py = L::add(ey, L::mul(dy, time)), pz = L::add(ez, L::mul(dz, time));
        const BoxCells<L> cells = boxCells<L>(p.table, px, py, pz, L::firstLanes(m));
        const I entry = L::gatherInt(p.table.entries, cells.slot, cells.inside);
        if (!L::allNonNegative(entry, L::firstLanes(m))) return i;
        const D d = boxSample<L>(p.table, cells, entry);
        if (m == N) {
            L::store(out + i, d);
        } else {
            double v[N];
            L::store(v, d);
            for (int l = 0; l < m; ++l) out[i + l] = v[l];
        }
    }
    return p.n;
}

} // namespace
} // namespace zeta
