#pragma once
/// @file shadow_rays_kernel.h
/// @brief The shadow-ray march of shadow_rays.h, written once over a lanes type (lanes_avx2.h:
/// 4 lanes, lanes_avx512.h: 8) for kernels_avx2.cpp and kernels_avx512.cpp. Include it
/// nowhere else (why an unnamed namespace: see brick_run_kernel.h).
///
/// Per iteration, one lattice point of every lane's ray: its position (Ray::operator()'s
/// eye + dir t, the units compiled without FMA contraction so that it rounds as the scalar
/// loop does), cell and fractions; its block's entry in the table (one gather); the eight
/// corners as four +z pairs; BoxSampler's seven lerps in float with double weights; the depth
/// term and the stop test, lane by lane as the scalar loop forms them.

#include "simd/box_sample_lanes.h"
#include "simd/shadow_rays.h"

namespace zeta {
namespace {

template <typename L>
void
marchShadowRaysLanes(const ShadowLight& s, const ShadowRay* rays, int count, double* depthOut, ShadowLanes& st)
{
    using D = typename L::D;
    using I = typename L::I;
    constexpr int N = L::N;
    const BrickTable& table = s.table;
    const D dx = L::set1(s.dir[0]), dy = L::set1(s.dir[1]), dz = L::set1(s.dir[2]);
    const D h = L::set1(s.h), gain = L::set1(s.gain), cutoff = L::set1(s.cutoff), limit = L::set1(s.limit);
    const D one = L::set1(1.0), ended = L::set1(-__builtin_inf());

    // The lanes' state lives in registers; starting rays on lanes goes through st. A lane
    // holding a ray is active until the group ends, and live until its lattice ends or its
    // depth passes the limit. Why two sets: live depends on the last sample's loads and
    // arithmetic, active only on the group's branch, so that the loads of one lattice point
    // need not wait for the sums of the one before (with live in the loads' masks smoke1's
    // render phase took 0.097 s, with active there 0.079 s; a branch per lane's end, which
    // waits for them at every misprediction, measured the same 0.079 s).
    D ex, ey, ez, k, t1, depth;
    unsigned active = 0, live = 0;
    auto load = [&] {
        ex = L::load(st.eye[0]);
        ey = L::load(st.eye[1]);
        ez = L::load(st.eye[2]);
        k = L::load(st.k);
        t1 = L::load(st.t1);
        depth = L::load(st.depth);
        active = 0;
        for (int l = 0; l < N; ++l) active |= (st.ray[l] >= 0 ? 1u : 0u) << l;
        live = active;
    };
    auto save = [&] {
        // A stopped ray's lattice reads as ended (t1 = -inf) when loaded again.
        t1 = L::select(active & ~live, ended, t1);
        L::store(st.eye[0], ex);
        L::store(st.eye[1], ey);
        L::store(st.eye[2], ez);
        L::store(st.k, k);
        L::store(st.t1, t1);
        L::store(st.depth, depth);
    };
    load();
    std::int64_t samples = 0;
    st.blocked = 0;
    for (;;) {
        // Lanes whose lattice has not ended: k alone decides, not the sums.
        unsigned inRange = active & ~L::notLessEqual(L::mul(k, h), t1);
        live &= inRange;
        // The group is done: its rays hand their depths over, and the lanes take the next
        // rays (those with no sample done at once). Why groups: consecutive lit samples'
        // shadow rays run side by side through the same bricks (a lane taking the next ray
        // as soon as its own ended measured 0.108 s against 0.090 s on smoke1).
        if (live == 0) {
            save();
            for (int l = 0; l < N; ++l) {
                if (st.ray[l] >= 0) depthOut[st.ray[l]] = st.depth[l];
                st.ray[l] = -1;
                while (st.ray[l] < 0 && st.next < count) {
                    const ShadowRay& r = rays[st.next];
                    if (!(r.k0 * s.h <= r.t1)) {
                        depthOut[st.next++] = 0.0;
                        continue;
                    }
                    st.ray[l] = st.next++;
                    for (int a = 0; a < 3; ++a) st.eye[a][l] = r.eye[a];
                    st.k[l] = r.k0;
                    st.t1[l] = r.t1;
                    st.depth[l] = 0.0;
                }
            }
            load();
            if (active == 0) break;
            inRange = active;
        }
        // Every lane's lattice point and its block's entry: a brick, kEmptyBlock, or a sample
        // for the caller (-1, also outside the table).
        const D t = L::mul(k, h);
        const D px = L::add(ex, L::mul(dx, t)), py = L::add(ey, L::mul(dy, t)), pz = L::add(ez, L::mul(dz, t));
        const BoxCells<L> cells = boxCells<L>(table, px, py, pz, L::maskOf(inRange));
        const I entry = L::gatherInt(table.entries, cells.slot, cells.inside);
        const unsigned negative = L::negative(entry);
        // Only live lanes' samples go to the caller. Why inRange in the first test: lanes
        // past their lattice's end walk out of the table, and would take the branch at every
        // step only for live (which waits for the sums) to undo it.
        const unsigned blocked = inRange & negative & ~L::equal(entry, kEmptyBlock);
        if (blocked != 0 && (blocked & live) != 0) {
            save();
            st.blocked = blocked & live;
            break;
        }
        const unsigned occupied = live & ~negative;
        samples += __builtin_popcount(occupied);
        const D d = boxSample<L>(table, cells, entry);
        // Samples thinner than the cutoff are dropped; a taken one that passes the limit ends
        // the ray after it.
        const unsigned taken = occupied & L::notLess(d, cutoff);
        depth = L::select(taken, L::add(depth, L::div(L::mul(d, h), L::add(one, L::mul(t, gain)))), depth);
        live &= ~(taken & L::notLessEqual(depth, limit));
        k = L::add(k, one);
    }
    st.samples += samples;
}

} // namespace
} // namespace zeta
