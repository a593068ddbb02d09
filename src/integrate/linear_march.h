#pragma once
/// @file linear_march.h
/// @brief The linear rule: tau linear between consecutive samples.
///
/// Nodes are the ray's entry (t = 0), the lattice samples t_k = (k + offset) dt, the tail
/// sample and the exit (t = length). Between consecutive nodes a and b, tau is linear, so the
/// segment's transmittance is exactly
///     zeta = exp(-(tau_a + tau_b) / 2 * (t_b - t_a))      (trapezoid optical depth)
/// and, with the source L linear too, from L_f at the near node to L_b at the far one,
///     g = L_f (1 - Psi) + L_b (Psi - zeta),   Psi = (1 - zeta) / x,   x = optical depth
/// (Moreland's form; for constant L it is L (1 - zeta)). The rule is exact for a density
/// linear along the ray and second order otherwise. Runs of nodes in the gaps between spans
/// all hold the background value (and the source m.Le) and are integrated in closed form.

#include "integrate/ray_march.h"

namespace zeta {

namespace detail {

/// Below this optical depth the weights use their Taylor series: 1 - Psi = x/2 - x^2/6 + ...
/// formed as 1 - (1 - zeta)/x would cancel to nothing; the series' first omitted term,
/// x^5/720, is below double rounding there.
constexpr double kLinearSeriesDepth = 1e-3;

/// The share of a segment's opacity 1 - zeta that belongs to its near node's source:
/// 1 - Psi(x). The far node's share is (1 - zeta) - that = Psi - zeta.
inline double
nearSourceWeight(double x, double oneMinusZeta)
{
    if (x < kLinearSeriesDepth) return x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0)));
    return 1.0 - oneMinusZeta / x;
}

} // namespace detail

/// @brief Integrate one ray with the linear rule, tau and the source both linear between
/// nodes. Same contract as marchRay; @a source maps an index position to the RGB source L
/// inside spans (outside them it is m.Le).
template <typename ZetaT, typename SpansT, typename DensityF, typename SourceF>
RayResult
marchRayLinear(const RayLattice& ray, SpansT&& spans, DensityF&& density, SourceF&& source, const ZetaT& zeta,
               const EmissionAbsorption& m)
{
    RayResult r;
    const double dt = ray.dt, bg = m.backgroundValue;
    const double sigmaDt = m.sigmaPerValue * dt;

    // The node before the next segment; the entry's value is read once the first span is known.
    double tPrev = 0.0, vPrev = bg;
    openvdb::Vec3d LPrev = m.Le;
    bool first = true;

    // One segment from the previous node to (t, v, L). Full lattice steps use the table.
    auto segment = [&](double t, double v, const openvdb::Vec3d& L, bool fullStep) {
        const double x = fullStep ? sigmaDt * 0.5 * (vPrev + v) : m.sigmaPerValue * 0.5 * (vPrev + v) * (t - tPrev);
        const double omz = fullStep ? zeta.oneMinusZeta(x) : -std::expm1(-x);
        const double near = detail::nearSourceWeight(x, omz);
        r.C += (LPrev * near + L * (omz - near)) * r.T;
        r.alpha += r.T * omz;
        r.T *= fullStep ? zeta.zeta(x, omz) : std::exp(-x);
        if (r.T < RayResult::kFlushTransmittance) r.T = 0.0;
        tPrev = t;
        vPrev = v;
        LPrev = L;
        return r.T < m.minTransmittance;
    };
    // A node inside a span: density and source read there.
    auto node = [&](double t, bool fullStep) {
        ++r.samples;
        const openvdb::Vec3d p = ray.at(t);
        return segment(t, density(p), source(p), fullStep);
    };
    // Background nodes first .. first+count-1: one mixed segment onto the first, then a
    // closed-form run.
    auto gap = [&](std::int64_t first, std::int64_t count) {
        if (segment(ray.sampleTime(first), bg, m.Le, first > 0)) return true;
        const bool stop = detail::addHomogeneousRun<RiemannRule>(r, count - 1, sigmaDt * bg, zeta, m);
        tPrev = ray.sampleTime(first + count - 1);
        return stop;
    };
    bool exitInSpan = false;
    auto onSpan = [&](const Span& span) {
        ++r.spans;
        r.spanLength += std::min(span.t1, ray.length) - std::max(span.t0, 0.0);
        if (first) {
            if (span.t0 <= 0.0) {
                ++r.samples;
                vPrev = density(ray.at(0.0));
                LPrev = source(ray.at(0.0));
            }
            first = false;
        }
        exitInSpan = exitInSpan || (span.t0 <= ray.length && ray.length <= span.t1);
        return false;
    };
    auto onSamples = [&](std::int64_t k0, std::int64_t k1) {
        for (std::int64_t k = k0; k < k1; ++k) {
            if (node(ray.sampleTime(k), k > 0)) return true;
        }
        return false;
    };
    const LatticeEnd end = walkLattice(ray, spans, onSpan, gap, onSamples);
    if (end.stopped) return r.terminated = true, r;
    const double tailLength = end.tailLength, tTail = end.tTail;
    const bool tailInSpan = end.tailInSpan;
    if (tailLength > 0.0 && (tailInSpan ? node(tTail, false) : segment(tTail, bg, m.Le, false))) {
        return r.terminated = true, r;
    }
    r.terminated = exitInSpan ? node(ray.length, false) : segment(ray.length, bg, m.Le, false);
    return r;
}

/// @brief The linear rule with the medium's constant source m.Le everywhere.
template <typename ZetaT, typename SpansT, typename DensityF>
RayResult
marchRayLinear(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta,
               const EmissionAbsorption& m)
{
    return marchRayLinear(ray, spans, density, [&m](const openvdb::Vec3d&) { return m.Le; }, zeta, m);
}

} // namespace zeta
