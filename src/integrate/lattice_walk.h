#pragma once
/// @file lattice_walk.h
/// @brief One ray's sample lattice and its walk over the spans: the runs of samples between
/// spans, the samples inside them, and the last, shorter step. The primary march, the linear
/// rule and shadow rays all walk it, so a skipped span never moves a sample.

#include "core/ray_lattice.h"
#include "core/span.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace zeta {

/// @brief How a walk of a lattice ended, and its last, shorter step.
struct LatticeEnd {
    bool stopped = false;       ///< a callback asked to stop
    std::int64_t fullSteps = 0; ///< K: the lattice samples 0 .. K-1 of full steps
    double tailLength = 0.0;    ///< world length of the step from K dt to the ray's end
    double tTail = 0.0;         ///< where that step's sample sits
    bool tailInSpan = false;    ///< whether that sample lies in a span
};

/// @brief Walks @a ray's lattice front to back over @a spans (yielding Span{t0, t1} in
/// increasing t): for each span onSpan(span), then onGap(first, count) for the run of samples
/// before it that no span holds, then onSamples(k0, k1) for the samples [k0, k1) it holds
/// (called for every span, even one that holds none); after the last span, onGap for the run
/// up to the last full step. Runs of no samples are not reported. Each callback returns true
/// to stop the walk. The last, shorter step is the caller's: the walk says where it is.
template <typename SpansT, typename SpanF, typename GapF, typename SamplesF>
LatticeEnd
walkLattice(const RayLattice& ray, SpansT&& spans, SpanF&& onSpan, GapF&& onGap, SamplesF&& onSamples)
{
    LatticeEnd end;
    end.fullSteps = ray.fullSteps();
    end.tailLength = ray.length - double(end.fullSteps) * ray.dt;
    end.tTail = double(end.fullSteps) * ray.dt + ray.offset * end.tailLength;
    std::int64_t next = 0;  // first lattice index not yet walked
    while (auto span = spans.next()) {
        end.tailInSpan = end.tailInSpan || (span->t0 <= end.tTail && end.tTail < span->t1);
        if (onSpan(*span)) return end.stopped = true, end;
        const auto [k0, k1] = ray.samplesIn(*span, next, end.fullSteps);
        if (k0 > next && onGap(next, k0 - next)) return end.stopped = true, end;
        if (onSamples(k0, k1)) return end.stopped = true, end;
        next = k1;
    }
    if (end.fullSteps > next && onGap(next, end.fullSteps - next)) end.stopped = true;
    return end;
}

} // namespace zeta
