#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/progress_bar.h"
#include "core/error.h"
#include "render/atomic_file.h"
#include "render/image_io.h"
#include "render/reference.h"
#include "render/renderer.h"
#include "vdb/density_volume.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

namespace zeta::cli {

namespace {

/// Option values as typed; parsed strictly after CLI11 has split the command line.
struct RenderArgs {
    std::string input, output, png, grid;
    std::string sampler = "trilinear", quadrature = "riemann", zeta = "table";
    std::string tableSize, step, offset, seed, extinction, emission, background, minTransmittance;
    std::string eye, lookat, up, fov, ortho, res, threads;
    bool dense = false, stats = false, sanitize = false, fromLevelSet = false, jitter = false, reference = false;
};

bool
endsWith(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

RenderSettings
toSettings(const RenderArgs& a)
{
    RenderSettings s;
    s.sampler = a.sampler == "nearest" ? SamplerKind::Nearest : SamplerKind::Trilinear;
    s.quadrature = a.quadrature == "max"      ? Quadrature::Max
                   : a.quadrature == "exact"  ? Quadrature::Exact
                   : a.quadrature == "linear" ? Quadrature::Linear
                                              : Quadrature::Riemann;
    s.zeta = a.zeta == "exact" ? ZetaMode::Exact : ZetaMode::Table;
    if (!a.tableSize.empty()) s.tableSize = parseInt("--table-size", a.tableSize, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    if (!a.step.empty()) s.stepVoxels = parseNumber("--step", a.step);
    if (!a.offset.empty()) s.offset = parseNumber("--offset", a.offset);
    if (!a.seed.empty()) s.seed = parseUint64("--seed", a.seed);
    s.jitter = a.jitter;
    if (!a.extinction.empty()) s.extinction = parseNumber("--extinction", a.extinction);
    if (!a.emission.empty()) s.emission = parseVec3("--emission", a.emission);
    if (!a.background.empty()) s.background = parseVec3("--background", a.background);
    if (!a.minTransmittance.empty()) s.minTransmittance = parseNumber("--min-transmittance", a.minTransmittance);
    if (!a.eye.empty()) s.camera.eye = parseVec3("--eye", a.eye);
    if (!a.lookat.empty()) s.camera.lookat = parseVec3("--lookat", a.lookat);
    if (!a.up.empty()) s.camera.up = parseVec3("--up", a.up);
    if (!a.fov.empty()) s.camera.fovDegrees = parseNumber("--fov", a.fov);
    if (!a.ortho.empty()) s.camera.orthoWidth = parseNumber("--ortho", a.ortho);
    if (!a.res.empty()) std::tie(s.width, s.height) = parseResolution("--res", a.res);
    if (!a.threads.empty()) s.threads = parseInt("--threads", a.threads, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    s.dense = a.dense;
    validate(s);  // ranges are checked here, once, with the same messages as for library callers
    return s;
}

/// Refuses an output that would overwrite the input or could not be written.
void
checkOutput(const std::string& option, const std::string& path, const std::string& input)
{
    std::error_code ec;
    if (std::filesystem::equivalent(path, input, ec)) throw InputError(option + " " + path + ": is the input file");
    checkWritable(path);
}

void
printStats(const RenderResult& r, const DensityVolume& v)
{
    const RenderStats& s = r.stats;
    std::cout << std::fixed << std::setprecision(3);
    std::cout << "grid        " << v.label() << "\n"
              << "camera      " << r.camera.describe() << "\n"
              << "rays        " << s.rays << " (" << s.raysHit << " enter the volume)\n"
              << "samples     " << s.samples << "\n"
              << "spans       " << s.spans << "\n"
              << "skipped     " << std::setprecision(1) << 100.0 * s.skippedFraction()
              << "% of the ray length inside the volume's box\n"
              << "terminated  " << s.terminated << " rays (transmittance below the cut-off)\n"
              << std::setprecision(3) << "setup       " << s.setupSeconds << " s\n"
              << "integrate   " << s.seconds << " s on " << s.threads << " threads\n"
              << "rate        " << std::setprecision(1) << s.samplesPerSecond() / 1e6 << " M samples/s\n";
    if (v.badVoxels().total() > 0) std::cout << "sanitized   " << v.badVoxels().describe() << "\n";
}

void
run(const RenderArgs& a)
{
    const RenderSettings settings = toSettings(a);

    // Decide every output before any work, so a bad path costs nothing and writes nothing.
    std::string exr, png = a.png;
    if (endsWith(a.output, ".exr")) {
        exr = a.output;
    } else if (endsWith(a.output, ".png")) {
        if (!png.empty()) throw InputError("-o " + a.output + " and --png " + png + ": give one PNG output");
        png = a.output;
    } else {
        throw InputError("-o " + a.output + ": the output must end in .exr or .png");
    }
    if (!a.png.empty() && !endsWith(a.png, ".png")) throw InputError("--png " + a.png + ": must end in .png");
    if (!exr.empty()) checkOutput("-o", exr, a.input);
    if (!png.empty()) checkOutput(a.png.empty() ? "-o" : "--png", png, a.input);

    const DensityVolume volume = DensityVolume::load(
        a.input, a.grid, a.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse, a.fromLevelSet);
    if (volume.badVoxels().total() > 0 || volume.badVoxels().badBackground) {
        std::cerr << "zeta: warning: " << volume.label() << ": " << volume.badVoxels().describe()
                  << " rendered as 0 (--sanitize)\n";
    }

    RenderResult result;
    {
        auto bar = std::make_shared<ProgressBar>();
        const ProgressCallback progress = [bar](double f) { bar->update(f); };
        if (a.reference) {
            ReferenceResult ref = renderReference(volume, settings, progress);
            if (!ref.converged) {
                std::cerr << "zeta: warning: the reference did not converge: halving the step to " << ref.stepVoxels
                          << " voxels still changed a pixel by " << ref.lastChange << "\n";
            }
            result = std::move(ref.render);
        } else {
            result = render(volume, settings, progress);
        }
    }
    if (!exr.empty()) writeExr(result.image, exr);
    if (!png.empty()) writePng(result.image, png);

    if (a.stats) printStats(result, volume);
    std::cout << std::fixed << std::setprecision(3) << "zeta: wrote";
    if (!exr.empty()) std::cout << " " << exr;
    if (!png.empty()) std::cout << " " << png;
    std::cout << " (" << settings.width << "x" << settings.height << ", "
              << result.stats.setupSeconds + result.stats.seconds << " s)\n";
}

} // namespace

std::function<void()>
addRenderCommand(CLI::App& app)
{
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "Render a fog volume to OpenEXR (and/or PNG)");
    cmd->add_option("input", args->input, "Input .vdb file")->required();
    cmd->add_option("-o,--output", args->output, "Output image: .exr (float RGBA) or .png (8-bit sRGB)")->required();
    cmd->add_option("--png", args->png, "Also write an 8-bit sRGB PNG preview");
    cmd->add_option("--grid", args->grid, "Grid to render: NAME or NAME[K] (default: 'density', else the first scalar grid)");
    cmd->add_option("--sampler", args->sampler, "Reconstruction: trilinear or nearest (default trilinear)")
        ->check(CLI::IsMember({"trilinear", "nearest"}));
    cmd->add_option("--quadrature", args->quadrature,
                    "Rule: riemann, g=L(1-zeta) (default); max, g=L*tau*dt; exact, cell by cell (nearest); "
                    "linear, tau linear between samples")
        ->check(CLI::IsMember({"riemann", "max", "exact", "linear"}));
    cmd->add_option("--offset", args->offset, "Where the sample sits in each step, in [0,1) (default 0.5: midpoint)");
    cmd->add_flag("--jitter", args->jitter, "Draw the offset per pixel from a seeded hash (turns banding into noise)");
    cmd->add_option("--seed", args->seed, "Seed of --jitter (default 0)");
    cmd->add_flag("--reference", args->reference,
                  "Render the converged reference instead (double, exact exp, no cut-off; exact rule for nearest, "
                  "linear rule halving the step until no pixel changes by more than 1e-7 for trilinear)");
    cmd->add_option("--zeta", args->zeta, "Per-step opacity: table (precomputed) or exact (expm1 per sample)")
        ->check(CLI::IsMember({"table", "exact"}));
    cmd->add_option("--table-size", args->tableSize, "Intervals of the opacity table (default 4096)");
    cmd->add_option("--step", args->step, "Step, in voxels of the shortest voxel edge (default 0.5)");
    cmd->add_option("--extinction", args->extinction, "sigma_t per unit density, per world unit (default 1)");
    cmd->add_option("--emission", args->emission, "Source radiance L as R,G,B (default 1,1,1)");
    cmd->add_option("--background", args->background, "Background I0 as R,G,B (default 0,0,0)");
    cmd->add_option("--min-transmittance", args->minTransmittance, "Stop a ray when T falls below this; 0 never (default 1e-6)");
    cmd->add_flag("--dense", args->dense, "Integrate through a dense copy of the grid: the reference path");
    cmd->add_option("--eye", args->eye, "Camera position X,Y,Z in world units (default: frame the volume)");
    cmd->add_option("--lookat", args->lookat, "Point the camera looks at X,Y,Z (default: the volume's centre)");
    cmd->add_option("--up", args->up, "Up direction X,Y,Z (default 0,1,0)");
    cmd->add_option("--fov", args->fov, "Vertical field of view in degrees (default 40)");
    cmd->add_option("--ortho", args->ortho, "Orthographic camera of this world width");
    cmd->add_option("--res", args->res, "Image size WxH (default 640x480)");
    cmd->add_option("--threads", args->threads, "Threads (default 0: all cores)");
    cmd->add_flag("--stats", args->stats, "Print rays, samples, spans, skipped length, time and rate");
    cmd->add_flag("--from-level-set", args->fromLevelSet, "Render a level-set grid as the fog volume sdfToFogVolume makes of it");
    cmd->add_flag("--sanitize", args->sanitize, "Render NaN, infinite and negative voxels as 0 instead of refusing");
    return [args] { run(*args); };
}

} // namespace zeta::cli
