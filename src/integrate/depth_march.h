#pragma once
/// @file depth_march.h
/// @brief The telescoped march: a ray whose source is constant along it needs only its
/// optical depth.
///
/// With the riemann rule and a source L the same at every sample (a constant source, the
/// ambient, or none), the product/sum telescopes:
///     sum_i T_i L (1 - zeta_i) = L sum_i (T_i - T_{i+1}) = L (1 - T_N),   T_N = exp(-tau),
/// tau = sigma_per_value * D and D the density integral over the ray's lattice (the same
/// samples, gaps and tail step as integrateRay). So the march sums densities and takes one
/// exp (and one expm1, for the opacity's relative precision) per ray and channel. The stop
/// test on T becomes one on D: every channel's T < minTransmittance once D > stopDepth.

#include "core/hot_inline.h"
#include "integrate/lattice_walk.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace zeta {

/// @brief What a telescoped ray accumulated.
struct DepthResult {
    double D = 0.0;             ///< density integral over the ray (density x world units)
    std::uint64_t samples = 0;  ///< density evaluations
    std::uint64_t spans = 0;
    double spanLength = 0.0;    ///< world length inside spans
    bool terminated = false;    ///< D passed stopDepth
};

/// @brief The densities of lattice samples [k0, k1) of @a ray summed in order, stopping after
/// the first sample at which the sum exceeds @a limit; @a taken is the samples summed.
/// @details The scalar form, for any sampler; a sampler with a faster one (whole runs in
/// SIMD) provides a member sumSamples of the same contract, which this prefers.
template <typename SamplerT>
ZETA_HOT_INLINE double
sumSamples(SamplerT& density, const RayLattice& ray, std::int64_t k0, std::int64_t k1, double limit,
           std::int64_t& taken)
{
    if constexpr (requires { density.sumSamples(ray, k0, k1, limit, taken); }) {
        return density.sumSamples(ray, k0, k1, limit, taken);
    } else {
        double sum = 0.0;
        for (std::int64_t k = k0; k < k1; ++k) {
            sum += density(ray.at(ray.sampleTime(k)));
            if (sum > limit) {
                taken = k - k0 + 1;
                return sum;
            }
        }
        taken = k1 - k0;
        return sum;
    }
}

/// @brief The density integral of one ray over the lattice samples its spans cover, the runs
/// between them holding @a background, and the last, shorter step.
/// @param spans     yields Span{t0, t1} in increasing t (SpanWalker, or WholeRay for dense)
/// @param density   index position -> density, per thread
/// @param stopDepth D past which the ray stops (inf: never): it ends at the first sample that
///                  takes D past it, as integrateRay ends at the first that takes T below
///                  minTransmittance
template <typename SpansT, typename SamplerT>
DepthResult
integrateDepth(const RayLattice& ray, SpansT&& spans, SamplerT& density, double background, double stopDepth)
{
    DepthResult r;
    const double dt = ray.dt;
    // D = (sum of span samples + gap samples * background) * dt, summed per sample count so
    // that the stop test sees the same total the midpoint rule forms.
    double sum = 0.0;
    const double limit = stopDepth / dt;
    auto onSpan = [&](const Span& span) {
        ++r.spans;
        r.spanLength += std::min(span.t1, ray.length) - std::max(span.t0, 0.0);
        return false;
    };
    auto onGap = [&](std::int64_t, std::int64_t count) {
        // A run that passes the limit stops at the step that passes it, as the product does.
        const double room = limit - sum;
        const double n = background > 0.0 && double(count) * background > room
                             ? std::min(double(count), std::floor(room / background) + 1.0)
                             : double(count);
        sum += n * background;
        return sum > limit;
    };
    auto onSamples = [&](std::int64_t k0, std::int64_t k1) {
        if (k1 <= k0) return false;
        std::int64_t taken = 0;
        sum += sumSamples(density, ray, k0, k1, limit - sum, taken);
        r.samples += std::uint64_t(taken);
        return sum > limit;
    };
    const LatticeEnd end = walkLattice(ray, spans, onSpan, onGap, onSamples);
    r.D = sum * dt;
    if (end.stopped) {
        r.terminated = true;
        return r;
    }
    // The last, shorter step, at its real length.
    if (end.tailLength > 0.0) {
        double tail = background;
        if (end.tailInSpan) {
            tail = density(ray.at(end.tTail));
            ++r.samples;
        }
        r.D += tail * end.tailLength;
        r.terminated = r.D > stopDepth;
    }
    return r;
}

} // namespace zeta
