#pragma once
/// @file output_options.h
/// @brief `zeta render`'s outputs: -o, --png, --aov, --deep and the EXR format options, as
/// typed and as the outputs of a scene.

#include "zeta/scene.h"
#include "zeta/settings.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace zeta::cli {

/// Output option values as typed (empty: not given).
struct OutputArgs {
    std::string output, png, deep, deepSamples, aov, exrCompression;
    bool exrHalf = false;
};

/// Registers the output options on @a cmd in --help's group @a group, storing into @a args.
void addOutputOptions(CLI::App* cmd, OutputArgs& args, const RenderSettings& defaults, const std::string& group);

/// @brief The outputs @a a name, over @a scene's: -o replaces a scene file's outputs, --png and
/// --deep add theirs; the settings' AOVs become every output's, and --deep-samples is set.
/// @throw InputError naming the option for a bad path or combination.
void applyOutputArgs(const OutputArgs& a, Scene& scene);

/// --exr-half and --exr-compression: the format of every EXR output (a scene file's too; a
/// deep one stays float). @throw InputError if no output is an EXR.
void applyExrFormat(const OutputArgs& a, std::vector<Output>& outputs);

/// Refuses a farm part's output that is not an .exr (zeta merge stitches EXRs only).
void checkPartOutputs(const std::vector<Output>& outputs);

} // namespace zeta::cli
