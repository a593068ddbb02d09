#pragma once
/// @file error_estimate.h
/// @brief Ask for accuracy, get it: a per-pixel error estimate from the render itself, and
/// the step that keeps it below a tolerance.

#include "render/renderer.h"

#include <vector>

namespace zeta {

/// @brief The observed order p of the discretization error of a rule: error ~ C dt^p.
/// @details Midpoint-sampled riemann and the linear rule are second order; riemann sampled
/// off the midpoint (or jittered) and max are first order; the exact rule has no step (0).
int ruleOrder(const RenderSettings& settings);

/// @brief A render with its Richardson error estimate.
struct EstimatedRender {
    RenderResult render;        ///< the image at the step asked for (with an "error" layer)
    std::vector<float> error;   ///< per pixel: max over RGBA of |I_dt - I_dt/2| 2^p / (2^p - 1)
    double maxError = 0.0, rmsError = 0.0;
    double stepVoxels = 0.0;    ///< the step of `render`
    int order = 0;
    int renders = 0;            ///< how many renders it took
};

/// @brief Render at settings.stepVoxels and at half of it, on the same lattice anchor;
/// estimate the error of the first by Richardson extrapolation: if I_dt = I + C dt^p, then
/// I_dt - I = (I_dt - I_dt/2) 2^p / (2^p - 1). (The error of I_dt/2 is that over 2^p.)
EstimatedRender renderWithErrorEstimate(const VolumeScene& volume, const RenderSettings& settings,
                                        const RenderControl& control = {});

/// @brief Find the largest step whose estimated max error is at most @a tolerance, starting
/// from settings.stepVoxels and predicting the next step from the order, and render with it.
/// @throw InputError if @a tolerance is not positive.
EstimatedRender renderToTolerance(const VolumeScene& volume, const RenderSettings& settings, double tolerance,
                                  const RenderControl& control = {});

} // namespace zeta
