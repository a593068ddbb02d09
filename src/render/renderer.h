#pragma once
/// @file renderer.h
/// @brief Rendering a scene's volume into an image, in parallel over image tiles.

#include "render/volume_scene.h"
#include "zeta/camera.h"
#include "zeta/control.h"
#include "zeta/deep_image.h"
#include "zeta/image.h"
#include "zeta/settings.h"
#include "zeta/stats.h"

#include <optional>

namespace zeta {

struct RenderResult {
    Image image;
    std::optional<DeepImage> deep;  ///< settings.deep: the deep image (its window the image's)
    RenderStats stats;
    Camera camera;
};

/// @brief Render @a scene with the numerics of @a settings.
/// @details The kernel is specialized for the effects the scene has (VolumeScene::effects):
/// nothing the scene lacks is computed. The image is bit-identical for any thread count:
/// each pixel is integrated on its own. The world step is settings.stepVoxels times the
/// density grid's shortest voxel edge. AOV layers named in settings.aovs are added to the
/// image (kernel.cpp names their channels).
/// @throw InputError for invalid settings or a model the chosen rule cannot integrate.
/// @throw RenderCancelled if @a control's token is raised before it ends.
RenderResult render(const VolumeScene& scene, const RenderSettings& settings, const RenderControl& control = {});

} // namespace zeta
