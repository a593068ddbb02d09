#pragma once
/// @file emission_run_kernel.h
/// @brief The SIMD product/sum over an EmissionRun, written once over a lanes type
/// (lanes_avx2.h, lanes_avx512.h) for kernels_avx2.cpp and kernels_avx512.cpp. Include it
/// nowhere else (why an unnamed namespace: see brick_run_kernel.h).
///
/// Per iteration, N consecutive samples: the density (and the field) trilinear from the
/// bricks as trilinear_lanes.h reads them; the step's depth x and 1 - zeta from the opacity
/// table (two gathers of phi); j from the emission table (six gathers, three channels at two
/// nodes); g per channel. Then the front-to-back recurrence over the group as a scan: the
/// transmittance before each sample is T times the exclusive prefix product of the group's
/// zetas (log2 N shifts and multiplies), so C and alpha take one dot product each. A group
/// after which T would fall below the stop or flush threshold runs the scalar recurrence lane
/// by lane, stopping where the scalar march stops.

#include "simd/emission_run.h"
#include "simd/trilinear_lanes.h"

namespace zeta {
namespace {

template <typename L>
EmissionRunEnd
marchEmissionRunLanes(const EmissionRun& run, EmissionRay& ray)
{
    using D = typename L::D;
    using I = typename L::I;
    constexpr int N = L::N;
    const BrickRun& r = run.density;
    const OpacityTableView& opacity = run.opacity;
    const EmissionTableView& emission = run.emission;
    const D ex = L::set1(r.entry[0]), ey = L::set1(r.entry[1]), ez = L::set1(r.entry[2]);
    const D dx = L::set1(r.dir[0]), dy = L::set1(r.dir[1]), dz = L::set1(r.dir[2]);
    const D dt = L::set1(r.dt), offset = L::set1(r.offset), lane = L::iota();
    const D zero = L::set1(0.0), one = L::set1(1.0), sigma = L::set1(run.sigma);
    const D thin = L::set1(opacity.thinDepth), opacityInvH = L::set1(opacity.invH);
    const I opacityLast = L::set1i(opacity.last);
    const D emissionLo = L::set1(emission.lo), emissionInvH = L::set1(emission.invH);
    const D emissionTop = L::set1(double(emission.last + 1));
    const I emissionLast = L::set1i(emission.last), three = L::set1i(3);
    const D source[3] = {L::set1(run.source[0]), L::set1(run.source[1]), L::set1(run.source[2])};
    const bool fieldGrid = run.field.entries != nullptr;
    EmissionRunEnd end;
    double C[3] = {ray.C[0], ray.C[1], ray.C[2]};
    double T = ray.T, alpha = ray.alpha;
    for (int i = 0; i < r.n; i += N) {
        const int m = r.n - i < N ? r.n - i : N;  // not std::min: no library code in these units
        const auto lanes = L::firstLanes(m);
        const unsigned live = L::bits(lanes);
        // The samples' values: the density, and the field where it is a grid of its own.
        const D t = L::mul(L::add(L::add(L::set1(double(r.k0 + i)), lane), offset), dt);
        const TrilinearCells<L> cells =
            trilinearCells<L>(L::add(ex, L::mul(dx, t)), L::add(ey, L::mul(dy, t)), L::add(ez, L::mul(dz, t)));
        const I brick = brickEntries<L>(r.table, cells, lanes);
        if (!L::allNonNegative(brick, lanes)) {
            end.blocked = true;
            break;
        }
        const D density = trilinearLanes<L>(r.table, cells, brick);
        D value = density;
        if (fieldGrid) {
            const I fieldBrick = brickEntries<L>(run.field, cells, lanes);
            if (!L::allNonNegative(fieldBrick, lanes)) {
                end.blocked = true;
                break;
            }
            value = trilinearLanes<L>(run.field, cells, fieldBrick);
        }
        // The step's depth, as the scalar march forms it; a step the table does not serve
        // (negative, thick, NaN) sends the group to the scalar path. Lanes past the run take
        // x = 0, which keeps their table reads in range.
        D x = L::mul(L::mul(sigma, density), dt);
        if ((L::notLess(x, thin) | L::notLessEqual(zero, x)) & live) {
            end.blocked = true;
            break;
        }
        x = L::select(live, x, zero);
        // 1 - zeta = x phi(x), phi linear between its nodes (OpticalTable::oneMinusZeta).
        const D u = L::mul(x, opacityInvH);
        const I node = L::mini(L::toInt(u), opacityLast);
        const D f = L::sub(u, L::toDoubleI(node));
        const D phi0 = L::gatherDouble(opacity.phi, node), phi1 = L::gatherDouble(opacity.phi + 1, node);
        const D omz = L::mul(x, L::add(phi0, L::mul(L::sub(phi1, phi0), f)));
        const D zeta = L::select(live, L::sub(one, omz), one);
        // The rule's weights of a radiance (w) and of an emission coefficient (ew).
        const D w = run.maxRule ? x : omz;
        const D ew = run.maxRule ? dt : L::select(L::greater(x, zero), L::mul(dt, L::div(omz, x)), dt);
        D g[3];
        for (int ch = 0; ch < 3; ++ch) g[ch] = L::mul(source[ch], w);
        if (run.emits) {
            // j = the table at the value (ValueTable::operator()): the low end for u <= 0
            // and NaN, the last node's value past the range.
            D ue = L::mul(L::sub(value, emissionLo), emissionInvH);
            ue = L::select(L::greater(ue, zero), ue, zero);
            ue = L::min(ue, emissionTop);
            const I k = L::mini(L::toInt(ue), emissionLast);
            const D fe = L::min(L::sub(ue, L::toDoubleI(k)), one);
            const I at = L::mullo(k, three);
            for (int ch = 0; ch < 3; ++ch) {
                const D a = L::gatherDouble(emission.rgb + ch, at), b = L::gatherDouble(emission.rgb + 3 + ch, at);
                g[ch] = L::add(g[ch], L::mul(L::add(a, L::mul(L::sub(b, a), fe)), ew));
            }
        }
        for (int ch = 0; ch < 3; ++ch) g[ch] = L::select(live, g[ch], zero);
        // The recurrence: T before each sample is T times the zetas before it in the group.
        const D through = L::prefixProduct(zeta);
        const double Tend = T * L::lastLane(through);
        if (Tend >= run.minTransmittance && Tend >= run.flushTransmittance) {
            const D before = L::mul(L::set1(T), L::shiftInOne(through));
            for (int ch = 0; ch < 3; ++ch) C[ch] += L::reduce(L::mul(before, g[ch]));
            alpha += L::reduce(L::mul(before, L::select(live, omz, zero)));
            T = Tend;
            end.taken = i + m;
            continue;
        }
        // T falls through a threshold in this group: lane by lane, as the scalar march.
        double gl[3][N], omzl[N], zl[N];
        for (int ch = 0; ch < 3; ++ch) L::store(gl[ch], g[ch]);
        L::store(omzl, omz);
        L::store(zl, zeta);
        for (int l = 0; l < m; ++l) {
            for (int ch = 0; ch < 3; ++ch) C[ch] += gl[ch][l] * T;
            alpha += T * omzl[l];
            T *= zl[l];
            if (T < run.flushTransmittance) T = 0.0;
            if (T < run.minTransmittance) {
                end.taken = i + l + 1;
                end.stopped = true;
                break;
            }
        }
        if (end.stopped) break;
        end.taken = i + m;
    }
    for (int ch = 0; ch < 3; ++ch) ray.C[ch] = C[ch];
    ray.T = T;
    ray.alpha = alpha;
    return end;
}

} // namespace
} // namespace zeta
