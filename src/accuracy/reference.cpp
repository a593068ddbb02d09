#include "accuracy/reference.h"

#include "zeta/image_difference.h"

#include <cmath>
#include <limits>

namespace zeta {

namespace {

/// Where the trilinear reference's step halving starts, in voxels.
constexpr double kFirstReferenceStep = 0.25;
/// The finest step it tries before giving up on kReferenceTolerance, in voxels.
constexpr double kFinestReferenceStep = 1.0 / 1024.0;
/// The same with lights: each sample casts shadow rays at the same step, so the cost grows
/// with the square of the halvings.
constexpr double kFinestLitReferenceStep = 1.0 / 32.0;

/// A change of this many float spacings of a pixel value is rounding of the float image,
/// not a change of the integral: near 1 one spacing is 1.2e-7, above kReferenceTolerance.
constexpr double kFloatRoundingSpacings = 2.0;

/// The largest per-channel change between two images that exceeds float rounding (else 0).
double
changeBeyondFloatRounding(const Image& a, const Image& b)
{
    double worst = 0.0;
    for (std::size_t k = 0; k < a.rgba.size(); ++k) {
        const double d = std::abs(double(a.rgba[k]) - double(b.rgba[k]));
        const float big = std::max(std::abs(a.rgba[k]), std::abs(b.rgba[k]));
        const double spacing = double(std::nextafter(big, INFINITY) - big);
        if (d > kFloatRoundingSpacings * spacing) worst = std::max(worst, d);
    }
    return worst;
}

} // namespace

ReferenceResult
renderReference(const VolumeScene& volume, const RenderSettings& settings, const RenderControl& control)
{
    RenderSettings s = settings;
    s.zeta = ZetaMode::Exact;
    s.minTransmittance = 0.0;  // no termination bias
    s.jitter = false;
    s.offset = 0.5;

    // The exact and linear rules integrate the grey constant-source model; anything else
    // converges by midpoint riemann, shadows marched at the primary step.
    const EffectSet e = volume.effects();
    // Those two rules write RGBA only: AOVs and a deep image take riemann too.
    const bool greyConstantSource =
        !e.chromatic && !e.emission && !e.transfer && !e.lights && s.aovs.empty() && !s.deep;
    ReferenceResult ref;
    if (s.sampler == SamplerKind::Nearest && greyConstantSource) {
        s.quadrature = Quadrature::Exact;
        ref.render = render(volume, s, control);
        ref.converged = true;
        return ref;
    }

    s.quadrature = greyConstantSource ? Quadrature::Linear : Quadrature::Riemann;
    s.shadows = ShadowMode::Exact;
    s.stepVoxels = s.shadowStepVoxels = kFirstReferenceStep;
    const double finest = e.lights ? kFinestLitReferenceStep : kFinestReferenceStep;
    ref.render = render(volume, s, control);
    ref.lastChange = std::numeric_limits<double>::infinity();
    while (s.stepVoxels * 0.5 >= finest) {
        s.stepVoxels *= 0.5;
        s.shadowStepVoxels = s.stepVoxels;
        RenderResult finer = render(volume, s, control);
        ref.lastChange = changeBeyondFloatRounding(finer.image, ref.render.image);
        ref.render = std::move(finer);
        ref.stepVoxels = s.stepVoxels;
        if (ref.lastChange <= kReferenceTolerance) {
            ref.converged = true;
            break;
        }
    }
    ref.render.image.metadata.emplace_back("zeta:reference",
                                           std::string(nameOf(s.quadrature)) + " rule, step " +
                                               std::to_string(ref.stepVoxels) +
                                               " voxels, last halving changed " + std::to_string(ref.lastChange));
    return ref;
}

} // namespace zeta
