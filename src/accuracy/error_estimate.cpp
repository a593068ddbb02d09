#include "accuracy/error_estimate.h"

#include "zeta/error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace zeta {

namespace {

/// The predicted step is shrunk by this much, so that one more try rarely is needed.
constexpr double kStepSafety = 0.8;
/// Give up refining after this many step predictions (each costs two renders).
constexpr int kMaxToleranceRounds = 8;
/// Never ask for a step finer than this, in voxels: beyond it float voxel data, not the
/// rule, limits accuracy, and the sample count explodes.
constexpr double kFinestStep = 1.0 / 1024.0;
/// The coarsest step it tries, in voxels: beyond it features between samples go unseen
/// by the estimate too.
constexpr double kCoarsestStep = 4.0;
/// Coarsen only when the estimate predicts at least this gain, and at most this much at once.
constexpr double kMinCoarsening = 1.5;
constexpr double kMaxCoarsening = 4.0;

std::string
numberText(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace

int
ruleOrder(const RenderSettings& s)
{
    switch (s.quadrature) {
    case Quadrature::Exact: return 0;
    case Quadrature::Max: return 1;
    case Quadrature::Linear: return 2;
    case Quadrature::Riemann: return (!s.jitter && s.offset == 0.5) ? 2 : 1;
    }
    return 1;
}

namespace {

/// Scale the primary step and the shadow step together: the error a lit render makes is
/// both steps' error, and an estimate from halving one alone would miss the other's.
void
scaleSteps(RenderSettings& s, double factor)
{
    s.stepVoxels *= factor;
    s.shadowStepVoxels *= factor;
}

} // namespace

EstimatedRender
renderWithErrorEstimate(const VolumeScene& volume, const RenderSettings& settings, const RenderControl& control)
{
    EstimatedRender e;
    e.order = ruleOrder(settings);
    e.stepVoxels = settings.stepVoxels;
    e.render = render(volume, settings, control);
    e.renders = 1;
    const std::size_t pixels = e.render.image.rgba.size() / 4;
    e.error.assign(pixels, 0.0f);

    if (e.order > 0) {
        // Why half the step, not twice: at twice the step, a voxel or two, the error is not
        // yet in its asymptotic regime (samples alias against the cells' kinks), and the
        // estimate overshoots by 2-4x on real files; between dt and dt/2 it holds.
        RenderSettings fine = settings;
        scaleSteps(fine, 0.5);
        const RenderResult other = render(volume, fine, control);
        ++e.renders;
        // I_dt - I_dt/2 = C dt^p (1 - 2^-p), so the error of I_dt is that times 2^p / (2^p - 1).
        const double factor = std::pow(2.0, e.order) / (std::pow(2.0, e.order) - 1.0);
        double sum = 0.0;
        for (std::size_t p = 0; p < pixels; ++p) {
            double d = 0.0;
            for (int c = 0; c < 4; ++c) {
                d = std::max(d, std::abs(double(e.render.image.rgba[p * 4 + c]) - other.image.rgba[p * 4 + c]));
            }
            const double err = d * factor;
            e.error[p] = float(err);
            e.maxError = std::max(e.maxError, err);
            sum += err * err;
        }
        e.rmsError = pixels ? std::sqrt(sum / double(pixels)) : 0.0;
    }
    e.render.image.layers.emplace_back("error", e.error);
    e.render.image.metadata.emplace_back("zeta:errorEstimate", "Richardson, order " + std::to_string(e.order) +
                                                                   ", max " + numberText(e.maxError) + ", rms " +
                                                                   numberText(e.rmsError));
    return e;
}

EstimatedRender
renderToTolerance(const VolumeScene& volume, const RenderSettings& settings, double tolerance,
                  const RenderControl& control)
{
    if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
        throw InputError("--tolerance " + numberText(tolerance) + ": must be a finite number > 0");
    }
    RenderSettings s = settings;
    int renders = 0;
    EstimatedRender e, best;
    bool met = false;
    for (int round = 0; round < kMaxToleranceRounds; ++round) {
        e = renderWithErrorEstimate(volume, s, control);
        renders += e.renders;
        if (e.order == 0) break;  // step-free: nothing to choose
        // error ~ C dt^p: the step that would just meet the tolerance, with a margin.
        const double ratio = e.maxError > 0.0 ? kStepSafety * std::pow(tolerance / e.maxError, 1.0 / e.order)
                                              : kMaxCoarsening;
        if (e.maxError <= tolerance) {
            best = e;
            met = true;
            // Met: a coarser step is faster, if the estimate leaves room for one.
            if (ratio < kMinCoarsening || s.stepVoxels >= kCoarsestStep) break;
            scaleSteps(s, std::min(kCoarsestStep, s.stepVoxels * std::min(ratio, kMaxCoarsening)) / s.stepVoxels);
        } else {
            if (met || s.stepVoxels <= kFinestStep) break;  // keep the last step that met it
            scaleSteps(s, std::max(kFinestStep, s.stepVoxels * std::min(0.5, ratio)) / s.stepVoxels);
        }
    }
    if (met) e = std::move(best);
    e.renders = renders;
    e.render.image.metadata.emplace_back("zeta:tolerance", numberText(tolerance) + (met ? " met" : " not met") +
                                                               " at step " + numberText(e.stepVoxels) + " voxels");
    return e;
}

} // namespace zeta
