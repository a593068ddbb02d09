#pragma once
/// @file reference.h
/// @brief The converged image the quadrature rules tend to, to measure them against.

#include "render/renderer.h"

namespace zeta {

/// @brief A reference render and how far it is known to be converged.
struct ReferenceResult {
    RenderResult render;
    double stepVoxels = 0.0;  ///< the step it ended at (0 for the step-free exact rule)
    double lastChange = 0.0;  ///< max per-channel change of the last halving of the step
    bool converged = false;   ///< lastChange <= kReferenceTolerance
};

/// Halving the reference's step must change no pixel channel by more than this.
constexpr double kReferenceTolerance = 1e-7;

/// @brief Render what the rules converge to for @a settings' scene and camera.
/// @details Double precision, exact exp, no early termination. Nearest sampler: the exact
/// cell-by-cell rule, converged by construction. Trilinear: the linear rule, halving the
/// step from a quarter voxel until halving changes no pixel by more than
/// kReferenceTolerance, beyond two float spacings of its value (the image's own rounding),
/// or the step reaches 1/1024 voxel, then converged is false.
ReferenceResult renderReference(const VolumeScene& volume, const RenderSettings& settings,
                                const RenderControl& control = {});

} // namespace zeta
