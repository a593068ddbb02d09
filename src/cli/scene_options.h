#pragma once
/// @file scene_options.h
/// @brief The options every command that renders a scene shares: the input (a .vdb file or
/// a .json scene file) and grid, the sampler, the medium, the camera, the image size and
/// the threads. Given with a scene file, each overrides what the file says.

#include "zeta/scene.h"
#include "zeta/settings.h"

#include <CLI/CLI.hpp>

#include <string>

namespace zeta::cli {

/// Scene option values as typed (empty: not given); parsed strictly after CLI11 has split
/// the command line.
struct SceneArgs {
    std::string input, grid, sampler;
    std::string extinction, emission, background, minTransmittance;
    std::string eye, lookat, up, fov, ortho, clip, res, threads;
    std::string velocity, shutter, fps, motionSamples;
    bool sanitize = false, fromLevelSet = false, motionBlur = false;
};

/// True if @a path names a scene file (.json, any case).
bool isSceneFile(const std::string& path);

/// @brief Registers the input positional and the scene options on @a cmd, storing into @a args.
/// @param defaults the command's defaults, named in the help text (e.g. its image size).
/// @param vdbRender whether the command has --model vdb_render, whose defaults the help names too.
void addSceneOptions(CLI::App* cmd, SceneArgs& args, const RenderSettings& defaults, bool vdbRender);

/// @brief The scene @a args describe: the scene file they name with every given option
/// overriding it, or the .vdb file with the CLI's emission-absorption model (absorption 1,
/// source 1) and @a defaults.
/// @details Values are parsed strictly (InputError naming the option); ranges are left to
/// validate(), which the caller runs once its own options are in.
Scene sceneFromArgs(const SceneArgs& args, const RenderSettings& defaults);

} // namespace zeta::cli
