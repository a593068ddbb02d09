#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/progress_bar.h"
#include "cli/scene_options.h"
#include "core/error.h"
#include "render/atomic_file.h"
#include "render/image_io.h"
#include "render/error_estimate.h"
#include "render/reference.h"
#include "render/renderer.h"
#include "vdb/density_volume.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

namespace zeta::cli {

namespace {

/// Option values as typed; parsed strictly after CLI11 has split the command line.
struct RenderArgs {
    SceneArgs scene;
    std::string output, png;
    std::string quadrature = "riemann", zeta = "table";
    std::string tableSize, step, offset, seed, tolerance;
    bool dense = false, stats = false, jitter = false, reference = false, estimateError = false;
};

bool
endsWith(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

RenderSettings
toSettings(const RenderArgs& a)
{
    RenderSettings s = sceneSettings(a.scene, RenderSettings{});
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
    if (!exr.empty()) checkOutput("-o", exr, a.scene.input);
    if (!png.empty()) checkOutput(a.png.empty() ? "-o" : "--png", png, a.scene.input);

    const DensityVolume volume = loadSceneVolume(a.scene);

    const double tolerance = a.tolerance.empty() ? 0.0 : parseNumber("--tolerance", a.tolerance);
    if (!a.tolerance.empty() && !(tolerance > 0.0)) throw InputError("--tolerance " + a.tolerance + ": must be > 0");
    if (a.reference && (a.estimateError || !a.tolerance.empty())) {
        throw InputError("--reference is converged already: it takes neither --estimate-error nor --tolerance");
    }

    RenderResult result;
    std::optional<EstimatedRender> estimate;
    {
        auto bar = std::make_shared<ProgressBar>();
        const ProgressCallback progress = [bar](double f) { bar->update(f); };
        if (!a.tolerance.empty()) {
            estimate = renderToTolerance(volume, settings, tolerance, progress);
        } else if (a.estimateError) {
            estimate = renderWithErrorEstimate(volume, settings, progress);
        }
        if (estimate) {
            result = std::move(estimate->render);
        } else if (a.reference) {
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
    if (a.stats && estimate) {
        std::cout << std::scientific << std::setprecision(3) << "error       estimated max " << estimate->maxError
                  << ", rms " << estimate->rmsError << " (Richardson, order " << estimate->order << ", step "
                  << std::defaultfloat << estimate->stepVoxels << " voxels, " << estimate->renders << " renders)\n";
    }
    if (!a.tolerance.empty() && estimate->maxError > tolerance) {
        std::cerr << "zeta: warning: --tolerance " << tolerance << " not met: estimated max error "
                  << estimate->maxError << " at step " << estimate->stepVoxels << " voxels\n";
    }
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
    addSceneOptions(cmd, args->scene, RenderSettings{});
    cmd->add_option("-o,--output", args->output, "Output image: .exr (float RGBA) or .png (8-bit sRGB)")->required();
    cmd->add_option("--png", args->png, "Also write an 8-bit sRGB PNG preview");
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
    cmd->add_flag("--estimate-error", args->estimateError,
                  "Also render at half the step and write a per-pixel error estimate as the EXR layer 'error' "
                  "(Richardson); --stats prints its max and RMS");
    cmd->add_option("--tolerance", args->tolerance,
                    "Pick the step so that the estimated max error stays below this (starting from --step)");
    cmd->add_flag("--dense", args->dense, "Integrate through a dense copy of the grid: the reference path");
    cmd->add_flag("--stats", args->stats, "Print rays, samples, spans, skipped length, time and rate");
    return [args] { run(*args); };
}

} // namespace zeta::cli
