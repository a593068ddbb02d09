#include "render/reference.h"

#include "render/image_difference.h"

#include <cmath>
#include <limits>

namespace zeta {

namespace {

/// Where the trilinear reference's step halving starts, in voxels.
constexpr double kFirstReferenceStep = 0.25;
/// The finest step it tries before giving up on kReferenceTolerance, in voxels.
constexpr double kFinestReferenceStep = 1.0 / 1024.0;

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
renderReference(const DensityVolume& volume, const RenderSettings& settings, const ProgressCallback& progress)
{
    RenderSettings s = settings;
    s.zeta = ZetaMode::Exact;
    s.minTransmittance = 0.0;  // no termination bias
    s.jitter = false;
    s.offset = 0.5;

    ReferenceResult ref;
    if (s.sampler == SamplerKind::Nearest) {
        s.quadrature = Quadrature::Exact;
        ref.render = render(volume, s, progress);
        ref.converged = true;
        return ref;
    }

    s.quadrature = Quadrature::Linear;
    s.stepVoxels = kFirstReferenceStep;
    ref.render = render(volume, s, progress);
    ref.lastChange = std::numeric_limits<double>::infinity();
    while (s.stepVoxels * 0.5 >= kFinestReferenceStep) {
        s.stepVoxels *= 0.5;
        RenderResult finer = render(volume, s, progress);
        ref.lastChange = changeBeyondFloatRounding(finer.image, ref.render.image);
        ref.render = std::move(finer);
        ref.stepVoxels = s.stepVoxels;
        if (ref.lastChange <= kReferenceTolerance) {
            ref.converged = true;
            break;
        }
    }
    ref.render.image.metadata.emplace_back("zeta:reference",
                                           "linear rule, step " + std::to_string(ref.stepVoxels) +
                                               " voxels, last halving changed " + std::to_string(ref.lastChange));
    return ref;
}

} // namespace zeta
