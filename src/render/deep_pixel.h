#pragma once
/// @file deep_pixel.h
/// @brief A ray's lattice steps as the samples of its deep pixel: at most N, each carrying a
/// bounded share of the pixel's opacity, their composite the ray's colour and opacity.

#include "zeta/deep_image.h"

#include <openvdb/openvdb.h>

#include <vector>

namespace zeta {

/// @brief One step of a ray (or a homogeneous run of steps) in view-axis distances (world
/// units from the eye): its own colour (associated, before what lies in front attenuates
/// it) and opacity 1 - zeta.
struct DeepStep {
    double z0, z1;
    openvdb::Vec3d C;
    double alpha;
};

/// @brief @a steps (front to back, as the march took them) merged into at most @a maxSamples
/// samples, appended to @a out.
/// @details Adjacent steps merge by the composite rule, alpha = 1 - (1 - a1)(1 - a2),
/// C = C1 + (1 - a1) C2, so the flattened pixel is the steps' own composite. A new sample
/// starts where the current one's share of the pixel's opacity (T in front of it times its
/// alpha) would pass 1/maxSamples of the whole, so each carries about an equal share; steps
/// that add nothing (no opacity, no colour) are dropped, and a pixel of only those has no
/// samples. Where the volume gives no opacity at all, samples take equal numbers of steps.
void mergeDeepSteps(const std::vector<DeepStep>& steps, int maxSamples, std::vector<DeepSample>& out);

} // namespace zeta
