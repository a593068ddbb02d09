#pragma once
/// @file deep_pixel.h
/// @brief A ray's lattice steps as the samples of its deep pixel: at most N, each carrying a
/// bounded share of the pixel's opacity, their composite the ray's colour and opacity.

#include "integrate/ray_steps.h"
#include "zeta/deep_image.h"
#include "zeta/settings.h"

#include <cstddef>
#include <string>
#include <vector>

namespace zeta {

/// @brief @a steps (front to back, as the march took them) merged into at most @a maxSamples
/// samples, appended to @a out, and their layer values to @a outLayers.
/// @details Adjacent steps merge by the composite rule, alpha = 1 - (1 - a1)(1 - a2),
/// C = C1 + (1 - a1) C2, so the flattened pixel is the steps' own composite. A new sample
/// starts at each step that takes the opacity gathered in front past a multiple of
/// 1/maxSamples of the pixel's, so each carries at most that share and its first step's; steps
/// that add nothing (no opacity, no colour) are dropped, and a pixel of only those has no
/// samples. Where the volume gives no opacity at all, samples take equal numbers of steps.
void mergeDeepSteps(const DeepSteps& steps, int maxSamples, std::vector<DeepSample>& out,
                    std::vector<float>& outLayers);

/// @brief The layers a deep image of @a settings holds (of @a lights lights): of the AOVs asked
/// for, those that split the colour (emission, scatter and, for several lights, each light's
/// scatter); transmittance is the samples' A, depth their Z.
std::vector<std::string> deepLayerNames(const RenderSettings& settings, std::size_t lights);

/// mergeDeepSteps of steps without layers.
void mergeDeepSteps(const std::vector<DeepStep>& steps, int maxSamples, std::vector<DeepSample>& out);

} // namespace zeta
