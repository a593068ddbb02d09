/// @file cloud_command.cpp
/// @brief `zeta cloud`: generate a large sparse fractal cloud (see generate/fractal_cloud.h)
/// and write it to a .vdb, for benchmarks that need a big volume without shipping one.

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "zeta/vdb_file.h"

#include <chrono>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace zeta::cli {

namespace {

/// Option values as typed (empty: not given); parsed strictly after CLI11 has split the command line.
struct CloudArgs {
    std::string out;
    std::string radius, falloff, octaves, frequency, threshold, softness, density, seed, voxelSize, drift, swirl;
};

FractalCloudSettings
toSettings(const CloudArgs& a)
{
    FractalCloudSettings s;
    constexpr int kAnyIntLo = std::numeric_limits<int>::min(), kAnyIntHi = std::numeric_limits<int>::max();
    // Ranges are validate()'s job, so the messages are the same for the library and the CLI.
    if (!a.radius.empty()) s.radius = parseInt("--radius", a.radius, kAnyIntLo, kAnyIntHi);
    if (!a.falloff.empty()) s.falloff = parseNumber("--falloff", a.falloff);
    if (!a.octaves.empty()) s.octaves = parseInt("--octaves", a.octaves, kAnyIntLo, kAnyIntHi);
    if (!a.frequency.empty()) s.frequency = parseNumber("--frequency", a.frequency);
    if (!a.threshold.empty()) s.threshold = parseNumber("--threshold", a.threshold);
    if (!a.softness.empty()) s.softness = parseNumber("--softness", a.softness);
    if (!a.density.empty()) s.density = parseNumber("--density", a.density);
    if (!a.seed.empty()) s.seed = parseUint64("--seed", a.seed);
    if (!a.voxelSize.empty()) s.voxelSize = parseNumber("--voxel-size", a.voxelSize);
    if (!a.drift.empty()) s.drift = parseVec3("--drift", a.drift);
    if (!a.swirl.empty()) s.swirl = parseNumber("--swirl", a.swirl);
    validate(s);
    return s;
}

void
run(const CloudArgs& a)
{
    const auto t0 = std::chrono::steady_clock::now();
    const WrittenGrid w = writeFractalCloud(toSettings(a), a.out);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const std::string& warning : w.warnings) std::cerr << "zeta: warning: " << warning << "\n";
    std::cout << "zeta: wrote " << a.out << " (grid '" << w.name << "', " << w.activeVoxels
              << " active voxels, index bbox " << w.indexBox << ", " << std::fixed << std::setprecision(1)
              << w.memoryMiB << " MiB in memory, " << w.seconds << " s to generate, " << total << " s in all)\n";
    if (!w.velocity.empty()) std::cout << "zeta: and its velocity, grid " << w.velocity << "\n";
}

} // namespace

std::function<void()>
addCloudCommand(CLI::App& app)
{
    auto args = std::make_shared<CloudArgs>();
    const FractalCloudSettings d;
    CLI::App* cmd = app.add_subcommand(
        "cloud", "Generate a large sparse cloud (fractal noise carved into a sphere) and write it to a .vdb");
    cmd->add_option("-o,--out,--output", args->out, "Output .vdb file (written whole or not at all)")->required();
    cmd->add_option("--radius", args->radius,
                    "Radius of the sphere, in voxels (default " + formatNumber(d.radius) + ": a bounding box of about " +
                        formatNumber(2 * d.radius) + " voxels a side)");
    cmd->add_option("--falloff", args->falloff,
                    "Width of the sphere's smooth edge, as a fraction of the radius (default " + formatNumber(d.falloff) + ")");
    cmd->add_option("--octaves", args->octaves, "Octaves of fractal noise, 1 to 16 (default " + formatNumber(d.octaves) + ")");
    cmd->add_option("--frequency", args->frequency,
                    "Noise cycles per voxel of the lowest octave (default " + formatNumber(d.frequency) + ")");
    cmd->add_option("--threshold", args->threshold,
                    "Noise value in [-1, 1) below which the cloud is empty: higher is sparser (default " +
                        formatNumber(d.threshold) + ")");
    cmd->add_option("--softness", args->softness,
                    "Noise range over which the density rises from 0 to its peak (default " + formatNumber(d.softness) + ")");
    cmd->add_option("--density", args->density, "Peak density (default " + formatNumber(d.density) + ")");
    cmd->add_option("--seed", args->seed, "Seed of the noise (default " + formatNumber(d.seed) + ")");
    cmd->add_option("--voxel-size", args->voxelSize, "World units per voxel (default " + formatNumber(d.voxelSize) + ")");
    cmd->add_option("--drift", args->drift,
                    "Also write a velocity grid 'vel' (for --motion-blur): this uniform drift, world units per second")
        ->type_name("X,Y,Z");
    cmd->add_option("--swirl", args->swirl,
                    "Also write a velocity grid 'vel': a turn about the y axis through the centre, radians per second "
                    "(with --drift, their sum)")
        ->type_name("RAD/S");
    return [args] { run(*args); };
}

} // namespace zeta::cli
