#pragma once
/// @file render_budget.h
/// @brief What a render would need, estimated before any work, and the limits it must stay
/// within: pixels in one image, memory against the machine's, samples against a sensible time.

#include "render/render_settings.h"
#include "render/volume_scene.h"

#include <cstddef>
#include <cstdint>

namespace zeta {

/// Most pixels one image (or one --crop / --tile part) may hold: 32768^2 (4 GiB of RGBA).
constexpr std::uint64_t kMaxImagePixels = std::uint64_t(32768) * 32768;
/// Most samples a render may need by the estimate: about 1000 core-hours at 30 M/s a core.
constexpr double kMaxRenderSamples = 1e14;
/// Most samples one primary ray takes; a longer march stops there (RenderStats::cappedRays).
constexpr std::int64_t kMaxRaySamples = std::int64_t(1) << 24;

/// @brief The estimate: bytes of each large allocation and an upper bound on samples.
struct RenderBudget {
    std::uint64_t pixels = 0;  ///< held by the image (a crop's only)
    double imageBytes = 0.0, denseBytes = 0.0, brickBytes = 0.0, cacheBytes = 0.0;
    /// Primary samples if every ray crossed the support box's diagonal (times the shadow
    /// samples of a diagonal per light with exact shadows).
    double samples = 0.0;

    double bytes() const { return imageBytes + denseBytes + brickBytes + cacheBytes; }
};

/// @brief The budget of rendering @a scene with @a s into an image of @a layers AOV channels.
RenderBudget estimateBudget(const VolumeScene& scene, const RenderSettings& s, std::size_t layers);

/// @brief Refuse, naming the option and what would fit, a budget over kMaxImagePixels, over
/// @a machineBytes of memory, or over kMaxRenderSamples. @throw InputError.
void checkBudget(const RenderBudget& budget, const RenderSettings& s, std::uint64_t machineBytes);

/// Physical memory of this machine, bytes.
std::uint64_t machineMemoryBytes();

} // namespace zeta
