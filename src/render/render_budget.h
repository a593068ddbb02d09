#pragma once
/// @file render_budget.h
/// @brief What a render would need, estimated before any work, and the limits it must stay
/// within: pixels in one image, memory against the machine's, samples against a sensible time.

#include "render/volume_scene.h"
#include "zeta/limits.h"
#include "zeta/settings.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace zeta {


/// @brief The estimate: bytes of each large allocation and an upper bound on samples.
struct RenderBudget {
    std::uint64_t pixels = 0;  ///< held by the image (a crop's only)
    double imageBytes = 0.0, denseBytes = 0.0, brickBytes = 0.0, cacheBytes = 0.0, mapBytes = 0.0;
    double deepBytes = 0.0;  ///< the deep image, if every pixel held its most samples
    /// Primary samples if every ray crossed the support box's diagonal (times the shadow
    /// samples of a diagonal per light with exact shadows).
    double samples = 0.0;

    double bytes() const { return imageBytes + denseBytes + brickBytes + cacheBytes + mapBytes + deepBytes; }
};

/// @brief The budget of rendering @a scene with @a s into an image of @a layers AOV channels.
RenderBudget estimateBudget(const VolumeScene& scene, const RenderSettings& s, std::size_t layers);

/// @brief Refuse, naming the option and what would fit, a budget over kMaxImagePixels, over
/// @a machineBytes of memory, or over kMaxRenderSamples. @throw InputError.
void checkBudget(const RenderBudget& budget, const RenderSettings& s, std::uint64_t machineBytes);

/// @brief The one line said before a large render starts (over a quarter of @a machineBytes,
/// over 10^8 pixels or over 10^11 samples by the estimate): what it needs, so a long wait is
/// expected. Empty for a render that is not large.
std::string largeRenderNote(const RenderBudget& budget, std::uint64_t machineBytes);

/// Physical memory of this machine, bytes.
std::uint64_t machineMemoryBytes();

} // namespace zeta
