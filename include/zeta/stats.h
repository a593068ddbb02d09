#pragma once
/// @file stats.h
/// @brief What a render did and what it cost.

#include <cstdint>
#include <string>

namespace zeta {

struct RenderStats {
    std::uint64_t rays = 0;        ///< primary rays (pixels)
    std::uint64_t raysHit = 0;     ///< rays that enter the volume's support box
    std::uint64_t samples = 0;        ///< density evaluations along primary rays
    std::uint64_t shadowSamples = 0;  ///< density evaluations along shadow rays (and filling shadow caches)
    std::uint64_t spans = 0;       ///< spans walked (one per ray on the dense path)
    std::uint64_t terminated = 0;  ///< rays stopped early by --min-transmittance
    std::uint64_t cappedRays = 0;  ///< rays whose march was cut at kMaxRaySamples (render_budget.h)
    std::uint64_t scatterings = 0;         ///< --integrator path: real collisions paths scattered at
    std::uint64_t majorantViolations = 0;  ///< --integrator path: samples above their majorant (0 unless a bug)
    std::uint64_t pixelsAboveTolerance = 0;  ///< --integrator path --tolerance: pixels that hit kMaxPathSamples first
    double boxLength = 0.0;        ///< world ray length inside the support box, summed
    double spanLength = 0.0;       ///< of which inside spans
    double seconds = 0.0;          ///< integration wall time (after setup)
    double setupSeconds = 0.0;     ///< span topology / dense copy / table
    int threads = 0;
    /// Memory of the side structures the render built beside the grid, in bytes.
    std::uint64_t maskBytes = 0;         ///< the span mask (dilated topology) and its intersector
    std::uint64_t brickBytes = 0;        ///< leaf bricks filled, with their index
    std::uint64_t bricksFilled = 0;      ///< bricks filled (those some ray reached)
    std::uint64_t bricksIndexed = 0;     ///< bricks that could have been filled
    std::uint64_t denseBytes = 0;        ///< dense copies (--dense)
    std::uint64_t shadowCacheBytes = 0;  ///< shadow caches (--shadows cache)
    std::uint64_t shadowMapBytes = 0;    ///< shadow maps (--shadows map)
    std::uint64_t majorantBytes = 0;     ///< the majorant grid (--integrator path)
    std::string effects;           ///< the effects the kernel computed (EffectSet::describe)
    std::string kernel;            ///< how it marched: "optical depth (telescoped), avx512", "product/sum"

    double skippedFraction() const { return boxLength > 0.0 ? 1.0 - spanLength / boxLength : 0.0; }
    double samplesPerSecond() const { return seconds > 0.0 ? double(samples) / seconds : 0.0; }
    std::uint64_t sideBytes() const { return maskBytes + brickBytes + denseBytes + shadowCacheBytes + shadowMapBytes + majorantBytes; }

    RenderStats& operator+=(const RenderStats& o)
    {
        rays += o.rays;
        raysHit += o.raysHit;
        samples += o.samples;
        shadowSamples += o.shadowSamples;
        spans += o.spans;
        terminated += o.terminated;
        cappedRays += o.cappedRays;
        scatterings += o.scatterings;
        majorantViolations += o.majorantViolations;
        pixelsAboveTolerance += o.pixelsAboveTolerance;
        boxLength += o.boxLength;
        spanLength += o.spanLength;
        return *this;
    }
};

} // namespace zeta
