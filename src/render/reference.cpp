#include "render/reference.h"

#include "render/image_difference.h"

#include <limits>

namespace zeta {

namespace {

/// Where the trilinear reference's step halving starts, in voxels.
constexpr double kFirstReferenceStep = 0.25;
/// The finest step it tries before giving up on kReferenceTolerance, in voxels.
constexpr double kFinestReferenceStep = 1.0 / 512.0;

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
        ref.lastChange = compareImages(finer.image, ref.render.image).maxAbs;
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
