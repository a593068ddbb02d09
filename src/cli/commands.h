#pragma once
/// @file commands.h
/// @brief The CLI's subcommands: each registers its options and runs after parsing.

#include "zeta/render_job.h"

#include <CLI/CLI.hpp>

#include <functional>

namespace zeta::cli {

/// Registers `zeta render` on @a app; the returned action runs it (call only if selected).
std::function<void()> addRenderCommand(CLI::App& app);
/// Registers `zeta render`'s options; the returned action builds and validates the job the
/// command line describes (reading a scene file it names) without loading the volume or
/// rendering: the CLI fuzzer's target.
std::function<RenderJob()> addRenderJobParser(CLI::App& app);
/// Registers `zeta info`.
std::function<void()> addInfoCommand(CLI::App& app);
/// Registers `zeta study`: every rule, step and opacity mode timed against the reference.
std::function<void()> addStudyCommand(CLI::App& app);
/// Registers `zeta cloud`: a generated large sparse fractal cloud, written to a .vdb.
std::function<void()> addCloudCommand(CLI::App& app);
/// Registers `zeta convert`: the density grid as zeta loads it, written to a new .vdb.
std::function<void()> addConvertCommand(CLI::App& app);
/// Registers `zeta merge`: EXR parts (farm tiles) stitched into the whole image.
std::function<void()> addMergeCommand(CLI::App& app);
/// Registers `zeta flatten`: a deep EXR composited to a flat image, optionally held out.
std::function<void()> addFlattenCommand(CLI::App& app);
/// Registers `zeta diff`; the action sets @a exitCode to 1 when the images differ too much.
std::function<void()> addDiffCommand(CLI::App& app, int& exitCode);

} // namespace zeta::cli
