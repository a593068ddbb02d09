#pragma once
/// @file scene_options.h
/// @brief The options every command that renders a scene shares: the input and grid, the
/// sampler, the medium, the camera, the image size and the threads.

#include "render/render_settings.h"
#include "vdb/density_volume.h"

#include <CLI/CLI.hpp>

#include <string>

namespace zeta::cli {

/// Scene option values as typed; parsed strictly after CLI11 has split the command line.
struct SceneArgs {
    std::string input, grid;
    std::string sampler = "trilinear";
    std::string extinction, emission, background, minTransmittance;
    std::string eye, lookat, up, fov, ortho, res, threads;
    bool sanitize = false, fromLevelSet = false;
};

/// @brief Registers the input positional and the scene options on @a cmd, storing into @a args.
/// @param defaults the command's defaults, named in the help text (e.g. its image size).
void addSceneOptions(CLI::App* cmd, SceneArgs& args, const RenderSettings& defaults);

/// @brief @a defaults with every scene option that was given parsed into it.
/// @details Values are parsed strictly (InputError naming the option); ranges are left to
/// validate(), which the caller runs once its own options are in.
RenderSettings sceneSettings(const SceneArgs& args, const RenderSettings& defaults);

/// @brief Loads the grid @a args name, warning on stderr about voxels --sanitize replaced.
/// @throw InputError naming the file and grid for any problem.
DensityVolume loadSceneVolume(const SceneArgs& args);

} // namespace zeta::cli
