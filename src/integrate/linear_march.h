#pragma once
/// @file linear_march.h
/// @brief The linear rule: tau linear between consecutive samples.
///
/// Nodes are the ray's entry (t = 0), the lattice samples t_k = (k + offset) dt, the tail
/// sample and the exit (t = length). Between consecutive nodes a and b, tau is linear, so the
/// segment's transmittance is exactly
///     zeta = exp(-(tau_a + tau_b) / 2 * (t_b - t_a))      (trapezoid optical depth)
/// and, for the constant source of the emission-absorption model, g = L (1 - zeta). The rule
/// is exact for a density linear along the ray and second order otherwise. Runs of nodes in
/// the gaps between spans all hold the background value and are integrated in closed form.

#include "integrate/ray_march.h"

namespace zeta {

/// @brief Integrate one ray with the linear rule. Same contract as marchRay.
template <typename ZetaT, typename SpansT, typename DensityF>
RayResult
marchRayLinear(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta,
               const EmissionAbsorption& m)
{
    RayResult r;
    const double dt = ray.dt, bg = m.backgroundValue;
    const double sigmaDt = m.sigmaPerValue * dt;
    const std::int64_t K = ray.fullSteps();
    const double tailLength = ray.length - double(K) * dt;
    const double tTail = double(K) * dt + ray.offset * tailLength;

    // The node before the next segment; the entry's value is read once the first span is known.
    double tPrev = 0.0, vPrev = bg;
    bool first = true;

    // One segment from the previous node to (t, v). Full lattice steps use the table.
    auto segment = [&](double t, double v, bool fullStep) {
        const double x = fullStep ? sigmaDt * 0.5 * (vPrev + v) : m.sigmaPerValue * 0.5 * (vPrev + v) * (t - tPrev);
        const double omz = fullStep ? zeta.oneMinusZeta(x) : -std::expm1(-x);
        r.addStep<RiemannRule>(x, omz, fullStep ? zeta.zeta(x, omz) : std::exp(-x), m.Le);
        tPrev = t;
        vPrev = v;
        return r.T < m.minTransmittance;
    };
    auto sample = [&](double t) {
        ++r.samples;
        return density(ray.at(t));
    };
    // Background nodes next .. k1-1: one mixed segment onto the first, then a closed-form run.
    std::int64_t next = 0;
    auto gap = [&](std::int64_t k1) {
        if (k1 <= next) return false;
        if (segment(ray.sampleTime(next), bg, next > 0)) return true;
        const bool stop = detail::addHomogeneousRun<RiemannRule>(r, k1 - next - 1, sigmaDt * bg, zeta, m);
        tPrev = ray.sampleTime(k1 - 1);
        next = k1;
        return stop;
    };

    bool tailInSpan = false, exitInSpan = false;
    while (auto span = spans.next()) {
        ++r.spans;
        r.spanLength += std::min(span->t1, ray.length) - std::max(span->t0, 0.0);
        if (first) {
            if (span->t0 <= 0.0) vPrev = sample(0.0);
            first = false;
        }
        tailInSpan = tailInSpan || (span->t0 <= tTail && tTail < span->t1);
        exitInSpan = exitInSpan || (span->t0 <= ray.length && ray.length <= span->t1);
        const auto [k0, k1] = ray.samplesIn(*span, next, K);
        if (gap(k0)) return r.terminated = true, r;
        for (std::int64_t k = k0; k < k1; ++k) {
            if (segment(ray.sampleTime(k), sample(ray.sampleTime(k)), k > 0)) return r.terminated = true, r;
        }
        next = k1;
    }
    if (gap(K)) return r.terminated = true, r;
    if (tailLength > 0.0 && segment(tTail, tailInSpan ? sample(tTail) : bg, false)) return r.terminated = true, r;
    r.terminated = segment(ray.length, exitInSpan ? sample(ray.length) : bg, false);
    return r;
}

} // namespace zeta
