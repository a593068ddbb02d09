#pragma once
/// @file renderer.h
/// @brief Rendering a density volume into an image, in parallel over image tiles.

#include "render/camera.h"
#include "render/image.h"
#include "render/render_settings.h"
#include "render/render_stats.h"
#include "vdb/density_volume.h"

#include <functional>

namespace zeta {

struct RenderResult {
    Image image;
    RenderStats stats;
    Camera camera;
};

/// Called from worker threads with the fraction of tiles done; must be thread-safe.
using ProgressCallback = std::function<void(double fraction)>;

/// @brief Render @a volume with the emission-absorption model of @a settings.
/// @details The image is bit-identical for any thread count: each pixel is integrated on
/// its own. The world step is settings.stepVoxels * volume.minVoxelSize().
/// @throw InputError for invalid settings.
RenderResult render(const DensityVolume& volume, const RenderSettings& settings,
                    const ProgressCallback& progress = {});

} // namespace zeta
