/// @file convert_command.cpp
/// @brief `zeta convert`: write the density volume exactly as zeta loads it, as a new .vdb.
///
/// The grid goes through convertVolume(), which loads it as `zeta render` does: converted to float,
/// validated (or sanitized), and with --from-level-set turned into the fog volume
/// openvdb::tools::sdfToFogVolume makes of it (interior as active tiles). The result is
/// written in full precision, so rendering OUT.vdb gives the image rendering IN.vdb with the
/// same options gives, and other renderers (vdb_render) can read the same density.

#include "cli/commands.h"
#include "zeta/vdb_file.h"

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

namespace zeta::cli {

namespace {

void
run(const ConvertJob& job)
{
    const WrittenGrid w = convertVolume(job);
    for (const std::string& warning : w.warnings) std::cerr << "zeta: warning: " << warning << "\n";
    std::cout << std::fixed << std::setprecision(3) << "zeta: wrote " << job.output << " (grid '" << w.name
              << "' from " << w.source << ", " << w.gridClass << ", " << w.activeVoxels << " active voxels, "
              << w.activeTiles << " active tiles, " << w.memoryMiB << " MiB in memory)\n";
}

} // namespace

std::function<void()>
addConvertCommand(CLI::App& app)
{
    auto args = std::make_shared<ConvertJob>();
    CLI::App* cmd = app.add_subcommand(
        "convert", "Write the density grid as zeta loads it (float, validated, level set as fog) to a new .vdb");
    cmd->add_option("input", args->input, "Input .vdb file")->required();
    cmd->add_option("-o,--out,--output", args->output, "Output .vdb file (written whole or not at all)")->required();
    cmd->add_option("--grid", args->grid,
                    "The grid: NAME or NAME[K] (default: 'density', else the first scalar grid)");
    cmd->add_flag("--from-level-set", args->fromLevelSet,
                  "Convert a level-set grid to the fog volume sdfToFogVolume makes of it (interior as active tiles)");
    cmd->add_flag("--sanitize", args->sanitize, "Write NaN, infinite and negative voxels as 0 instead of refusing");
    return [args] { run(*args); };
}

} // namespace zeta::cli
