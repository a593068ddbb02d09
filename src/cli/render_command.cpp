#include "cli/commands.h"
#include "cli/interrupts.h"
#include "cli/option_parsing.h"
#include "cli/output_options.h"
#include "cli/progress_bar.h"
#include "cli/scene_options.h"
#include "cli/stats_report.h"
#include "cli/vdb_render_options.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/zeta.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <span>

namespace zeta::cli {

namespace {

/// Option values as typed (empty: not given); parsed strictly after CLI11 has split the command line.
struct RenderArgs {
    SceneArgs scene;
    VdbRenderArgs vdb;
    OutputArgs out;
    std::string model = "zeta";
    std::string quadrature, zeta, shadows, simd;
    std::string tableSize, step, shadowStep, offset, seed, tolerance;
    std::string integrator, spp, maxBounces;
    std::string crop, tile, frames, framingFrame, missing = "error";
    bool dense = false, stats = false, jitter = false, reference = false, estimateError = false;
    bool skipExisting = false;
};

/// The scene with the render command's own options over it.
Scene
toScene(const RenderArgs& a)
{
    Scene scene = sceneFromArgs(a.scene, RenderSettings{});
    RenderSettings& s = scene.settings;
    if (!a.quadrature.empty()) s.quadrature = parseChoice<Quadrature>("--quadrature", a.quadrature);
    if (!a.zeta.empty()) s.zeta = parseChoice<ZetaMode>("--zeta", a.zeta);
    if (!a.simd.empty()) s.simd = parseChoice<SimdMode>("--simd", a.simd);
    if (!a.shadows.empty()) s.shadows = parseChoice<ShadowMode>("--shadows", a.shadows);
    if (!a.tableSize.empty()) s.tableSize = parseInt("--table-size", a.tableSize, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    if (!a.step.empty()) s.stepVoxels = parseNumber("--step", a.step);
    if (!a.shadowStep.empty()) s.shadowStepVoxels = parseNumber("--shadow-step", a.shadowStep);
    if (!a.offset.empty()) s.offset = parseNumber("--offset", a.offset);
    if (!a.seed.empty()) s.seed = parseUint64("--seed", a.seed);
    if (a.jitter) s.jitter = true;
    if (a.dense) s.dense = true;
    if (!a.integrator.empty()) s.integrator = parseChoice<Integrator>("--integrator", a.integrator);
    const int anyInt = std::numeric_limits<int>::max();
    if (!a.spp.empty()) s.path.spp = parseInt("--spp", a.spp, -anyInt, anyInt);
    if (!a.maxBounces.empty()) s.path.maxBounces = parseInt("--max-bounces", a.maxBounces, -anyInt, anyInt);
    if (s.integrator == Integrator::March && (!a.spp.empty() || !a.maxBounces.empty())) {
        throw InputError(std::string(a.spp.empty() ? "--max-bounces" : "--spp") +
                         " is an option of --integrator path (the march takes no samples and no bounces)");
    }

    applyOutputArgs(a.out, scene);
    return scene;
}

/// The part of the image --crop X0,Y0,X1,Y1 or --tile I/N names, if any.
std::optional<PixelRect>
cropOf(const RenderArgs& a, int width, int height)
{
    if (!a.crop.empty() && !a.tile.empty()) throw InputError("--crop and --tile: give one or the other");
    if (!a.crop.empty()) {
        const std::vector<double> v = parseNumberList("--crop", a.crop);
        auto whole = [](double x) { return x == std::floor(x) && std::abs(x) < double(1 << 30); };
        if (v.size() != 4 || !std::all_of(v.begin(), v.end(), whole)) {
            throw InputError("--crop " + a.crop + ": must be four whole pixel numbers X0,Y0,X1,Y1");
        }
        const PixelRect r{int(v[0]), int(v[1]), int(v[2]), int(v[3])};
        checkCrop(r, width, height);
        return r;
    }
    if (!a.tile.empty()) {
        const std::size_t slash = a.tile.find('/');
        if (slash == std::string::npos) throw InputError("--tile " + a.tile + ": must be I/N (tile I of N, from 0)");
        const int n = parseInt("--tile", a.tile.substr(slash + 1), 1, height);
        const int i = parseInt("--tile", a.tile.substr(0, slash), 0, n - 1);
        return tileOf(i, n, width, height);
    }
    return std::nullopt;
}

/// Prints a render's notice (a large render's estimate) on stderr, once however many renders
/// an accuracy mode makes.
NoticeCallback
noticeOnce()
{
    auto said = std::make_shared<bool>(false);
    return [said](const std::string& line) {
        if (*said) return;
        *said = true;
        std::cerr << "zeta: note: " << line << "\n";
    };
}

void
printWarnings(const RenderOutput& r)
{
    for (const std::string& w : r.warnings) std::cerr << "zeta: warning: " << w << "\n";
}

void
printWrote(const std::vector<Output>& outputs, const RenderOutput& result)
{
    std::cout << std::fixed << std::setprecision(3) << "zeta: wrote";
    for (const Output& out : outputs) std::cout << " " << out.path;
    std::cout << " (" << result.image.width << "x" << result.image.height << ", "
              << result.seconds << " s)\n";
}

/// Refuses options of the other model: each would be silently ignored.
void
checkModelOptions(const RenderArgs& a)
{
    const bool vdb = parseChoice<Model>("--model", a.model) == Model::VdbRender;
    const VdbRenderArgs& v = a.vdb;
    const std::pair<const char*, bool> vdbOnly[] = {
        {"--absorb", !v.absorb.empty()},     {"--scatter", !v.scatter.empty()},   {"--light", !v.light.empty()},
        {"--gain", !v.gain.empty()},         {"--cutoff", !v.cutoff.empty()},     {"--shadowstep", !v.shadowstep.empty()},
        {"--translate", !v.translate.empty()}, {"--rotate", !v.rotate.empty()}, {"--focal", !v.focal.empty()},
        {"--aperture", !v.aperture.empty()}, {"--camera", !v.camera.empty()},     {"--frame", !v.frame.empty()},
        {"--near", !v.near.empty()},         {"--far", !v.far.empty()},           {"--shadow-cache-spacing", !v.cacheSpacing.empty()}};
    const SceneArgs& sc = a.scene;
    const std::pair<const char*, bool> zetaOnly[] = {
        {"--aov", !a.out.aov.empty()},           {"--quadrature", !a.quadrature.empty()}, {"--zeta", !a.zeta.empty()},
        {"--table-size", !a.tableSize.empty()},  {"--shadow-step", !a.shadowStep.empty()},
        {"--offset", !a.offset.empty()},     {"--seed", !a.seed.empty()},             {"--jitter", a.jitter},
        {"--dense", a.dense},                {"--reference", a.reference},            {"--estimate-error", a.estimateError},
        {"--tolerance", !a.tolerance.empty()}, {"--sampler", !sc.sampler.empty()},    {"--extinction", !sc.extinction.empty()},
        {"--emission", !sc.emission.empty()}, {"--background", !sc.background.empty()},
        {"--min-transmittance", !sc.minTransmittance.empty()}, {"--eye", !sc.eye.empty()}, {"--ortho", !sc.ortho.empty()},
        {"--clip", !sc.clip.empty()},        {"--motion-blur", sc.motionBlur},        {"--shutter", !sc.shutter.empty()},
        {"--fps", !sc.fps.empty()},          {"--velocity", !sc.velocity.empty()},
        {"--motion-samples", !sc.motionSamples.empty()},        {"--deep", !a.out.deep.empty()},     {"--deep-samples", !a.out.deepSamples.empty()},
        {"--integrator", !a.integrator.empty()}, {"--spp", !a.spp.empty()},         {"--max-bounces", !a.maxBounces.empty()}};
    auto refuse = [](std::span<const std::pair<const char*, bool>> options, const char* why) {
        for (const auto& [name, given] : options) {
            if (given) throw InputError(std::string(name) + why);
        }
    };
    if (vdb) {
        refuse(zetaOnly, " is an option of zeta's own model, not of --model vdb_render");
    } else {
        refuse(vdbOnly, " is an option of --model vdb_render");
    }
}

/// --model vdb_render: vdb_render's optical model and camera, its option names and defaults.
RenderJob
vdbRenderJob(const RenderArgs& a)
{
    if (isSceneFile(a.scene.input)) throw InputError("--model vdb_render renders a .vdb file, not a scene file");
    RenderJob job;
    job.model = Model::VdbRender;
    job.vdbRender = vdbRenderSettings(a.vdb, a.step, a.scene.lookat, a.scene.up, a.scene.fov, a.scene.res,
                                      a.scene.threads);
    job.vdbRender.shadowCache = !a.shadows.empty() && vdbRenderShadowCache("--shadows", "--model vdb_render", a.shadows);
    if (!a.vdb.cacheSpacing.empty() && !job.vdbRender.shadowCache) {
        throw InputError("--shadow-cache-spacing is an option of --shadows cache");
    }
    job.vdbRender.crop = cropOf(a, job.vdbRender.width, job.vdbRender.height);
    if (!a.simd.empty()) job.vdbRender.simd = parseChoice<SimdMode>("--simd", a.simd);
    VolumeBinding& b = job.scene.volume;
    b.file = a.scene.input;
    b.density = a.scene.grid;
    b.sanitize = a.scene.sanitize;
    b.fromLevelSet = a.scene.fromLevelSet;
    if (!a.out.output.empty()) job.scene.outputs.push_back(Output{a.out.output, {}, {}, false});
    if (!a.out.png.empty()) job.scene.outputs.push_back(Output{a.out.png, {}, {}, false});
    if (job.scene.outputs.empty()) throw InputError("-o: no output given");
    return job;
}

/// zeta's own model: the scene with the command's options over it.
RenderJob
zetaJob(const RenderArgs& a)
{
    RenderJob job;
    job.scene = toScene(a);
    if (isSceneFile(a.scene.input)) job.sceneFile = a.scene.input;
    RenderSettings& s = job.scene.settings;
    s.crop = cropOf(a, s.width, s.height);
    if (!a.tolerance.empty()) job.accuracy.tolerance = parseNumber("--tolerance", a.tolerance);
    job.accuracy.reference = a.reference;
    job.accuracy.estimateError = a.estimateError;
    return job;
}

/// --frames: one line per frame, resumable with --skip-existing.
void
runSequence(const RenderArgs& a, const RenderJob& job)
{
    SequenceOptions options;
    options.range = FrameRange::parse(a.frames);
    const InterruptWatch watch;
    options.skipExisting = a.skipExisting;
    options.skipMissing = parseChoice<MissingFrames>("--missing", a.missing) == MissingFrames::Skip;
    if (!a.framingFrame.empty()) {
        options.framingFrame = parseInt("--framing-frame", a.framingFrame, std::numeric_limits<int>::min(),
                                        std::numeric_limits<int>::max());
    }
    renderSequence(job, options, [&](const FrameReport& f) {
        std::cout << "frame " << f.frame << " (" << f.index + 1 << "/" << f.count << ") ";
        switch (f.status) {
        case FrameReport::Status::SkippedExisting:
            std::cout << "skipped: " << f.outputs.front() << " exists\n";
            break;
        case FrameReport::Status::SkippedMissing:
            std::cout << "skipped: " << f.input << " is missing\n";
            break;
        case FrameReport::Status::Rendered:
            printWarnings(*f.output);
            if (a.stats) printStats(*f.output);
            std::cout << std::fixed << std::setprecision(3) << f.input << " -> " << f.outputs.front();
            for (std::size_t k = 1; k < f.outputs.size(); ++k) std::cout << ", " << f.outputs[k];
            std::cout << " (" << f.output->seconds << " s)\n";
            break;
        }
        std::cout.flush();
    }, [] {
        RenderControl control({}, &interruptToken());
        control.notice = noticeOnce();
        return control;
    }());
}

/// The job the options describe, validated, before any file is read.
RenderJob
jobOf(const RenderArgs& a)
{
    checkModelOptions(a);
    RenderJob job = parseChoice<Model>("--model", a.model) == Model::VdbRender ? vdbRenderJob(a) : zetaJob(a);
    applyExrFormat(a.out, job.scene.outputs);
    if (!a.crop.empty() || !a.tile.empty()) checkPartOutputs(job.scene.outputs);
    validate(job);  // the library's own checks, before any file is read
    return job;
}

void
run(const RenderArgs& a)
{
    const RenderJob job = jobOf(a);
    if (!a.frames.empty()) return runSequence(a, job);
    if (a.skipExisting || parseChoice<MissingFrames>("--missing", a.missing) != MissingFrames::Error ||
        !a.framingFrame.empty()) {
        throw InputError("--skip-existing, --missing and --framing-frame are options of --frames");
    }

    // Decide every output before any work, so a bad path costs nothing and writes nothing.
    checkOutputs(job.scene.outputs, {a.scene.input, job.scene.volume.file});
    RenderOutput result;
    const InterruptWatch watch;
    {
        auto bar = std::make_shared<ProgressBar>();
        RenderControl control([bar](double f) { bar->update(f); }, &interruptToken());
        control.notice = noticeOnce();
        result = render(job, control);
    }
    writeOutputs(result, job.scene.outputs);
    // A signal during the (atomic) write: the outputs are whole; stop with the signal's code.
    if (interruptToken().cancelled()) throw RenderCancelled();
    printWarnings(result);
    if (a.stats) printStats(result);
    printWrote(job.scene.outputs, result);
}

} // namespace

namespace {

/// Registers `zeta render` and its options on @a app, storing into @a args, in --help's groups.
void
addRenderOptions(CLI::App& app, const std::shared_ptr<RenderArgs>& args)
{
    CLI::App* cmd = app.add_subcommand("render", "Render a fog volume or a scene file to OpenEXR (and/or PNG)");
    const RenderSettings d;
    addSceneOptions(cmd, args->scene, d, true);
    const std::string outputs = "Outputs";
    addOutputOptions(cmd, args->out, d, outputs);
    cmd->add_flag("--stats", args->stats, "Print the effects, rays, samples, spans, skipped length, time and rate")
        ->group(outputs);
    cmd->add_option("--model", args->model, "Optical model: " + choiceHelp(Model::Zeta))
        ->type_name(choiceType<Model>())->group("Input and model");

    const std::string numerics = "Numerics (zeta model)";
    cmd->add_option("--quadrature", args->quadrature, "Rule: " + choiceHelp(d.quadrature))
        ->type_name(choiceType<Quadrature>())->group(numerics);
    cmd->add_option("--step", args->step,
                    "Step, in voxels of the shortest voxel edge (default " + formatNumber(d.stepVoxels) +
                        "; --model vdb_render: " + formatNumber(VdbRenderSettings{}.step) + ")")
        ->type_name("VOXELS")->group(numerics);
    cmd->add_option("--offset", args->offset,
                    "Where the sample sits in each step, in [0,1) (default " + formatNumber(d.offset) + ": midpoint)")
        ->type_name("FRACTION")->group(numerics);
    cmd->add_flag("--jitter", args->jitter, "Draw the offset per pixel from a seeded hash (turns banding into noise)")
        ->group(numerics);
    cmd->add_option("--seed", args->seed,
                    "Seed of --jitter and of --integrator path's random streams (default " + std::to_string(d.seed) + ")")
        ->type_name("UINT64")->group(numerics);
    cmd->add_option("--zeta", args->zeta, "Per-step opacity: " + choiceHelp(d.zeta))
        ->type_name(choiceType<ZetaMode>())->group(numerics);
    cmd->add_option("--table-size", args->tableSize,
                    "Intervals of the opacity table (default " + std::to_string(d.tableSize) + ")")
        ->type_name("INT")->group(numerics);
    cmd->add_flag("--dense", args->dense, "Integrate through a dense copy of the grid: the reference path")
        ->group(numerics);
    cmd->add_option("--simd", args->simd, "Inner loops' instructions: " + choiceHelp(d.simd))
        ->type_name(choiceType<SimdMode>())->group(numerics);

    const std::string lights = "Lights and shadows";
    cmd->add_option("--shadows", args->shadows, "Shadow transmittance: " + choiceHelp(d.shadows))
        ->type_name(choiceType<ShadowMode>())->group(lights);
    cmd->add_option("--shadow-step", args->shadowStep,
                    "Shadow-ray step, in voxels (default " + formatNumber(d.shadowStepVoxels) + ")")
        ->type_name("VOXELS")->group(lights);

    const std::string accuracy = "Accuracy (zeta model)";
    cmd->add_flag("--reference", args->reference,
                  "Render the converged reference instead (double, exact exp, no cut-off; exact rule for nearest, "
                  "linear rule halving the step until no pixel changes by more than 1e-7 for trilinear)")
        ->group(accuracy);
    cmd->add_flag("--estimate-error", args->estimateError,
                  "Also render at half the step and write a per-pixel error estimate as the EXR layer 'error' "
                  "(Richardson); --stats prints its max and RMS")
        ->group(accuracy);
    cmd->add_option("--tolerance", args->tolerance,
                    "Pick the step so that the estimated max error stays below this (starting from --step); "
                    "--integrator path: double each pixel's paths until its standard error is at most this")
        ->type_name("ERROR")->group(accuracy);

    const std::string paths = "Path tracing (zeta model)";
    cmd->add_option("--integrator", args->integrator, "Integrator: " + choiceHelp(d.integrator))
        ->type_name(choiceType<Integrator>())->group(paths);
    cmd->add_option("--spp", args->spp,
                    "--integrator path: paths a pixel (default " + std::to_string(d.path.spp) + "; with --tolerance, the first pass)")
        ->type_name("N")->group(paths);
    cmd->add_option("--max-bounces", args->maxBounces,
                    "--integrator path: scattering events a path may take, 0 emission-absorption, 1 single scattering "
                    "(default " + std::to_string(d.path.maxBounces) + ")")
        ->type_name("N")->group(paths);

    const std::string farm = "Farm tiles and sequences";
    cmd->add_option("--crop", args->crop,
                    "Render only pixels X0,Y0,X1,Y1 of the image (X1, Y1 exclusive; row 0 at the top) into an EXR "
                    "whose data window they are; zeta merge stitches parts")
        ->type_name("X0,Y0,X1,Y1")->group(farm);
    cmd->add_option("--tile", args->tile, "Render tile I of N (from 0): the image cut into N bands of rows")
        ->type_name("I/N")->group(farm);
    cmd->add_option("--frames", args->frames,
                    "Render frames FIRST-LAST[:STEP] (or N): the input and every output hold a frame pattern "
                    "(####, %04d or $F4), replaced per frame")
        ->type_name("RANGE")->group(farm);
    cmd->add_flag("--skip-existing", args->skipExisting,
                  "With --frames: leave frames whose outputs exist (resume an interrupted sequence)")
        ->group(farm);
    cmd->add_option("--framing-frame", args->framingFrame,
                    "With --frames: the frame whose volume frames the automatic camera (default: the first); farm "
                    "jobs rendering parts of a range give its first frame")
        ->type_name("FRAME")->group(farm);
    cmd->add_option("--missing", args->missing, "With --frames: " + choiceHelp(MissingFrames::Error))
        ->type_name(choiceType<MissingFrames>())->group(farm);
    addVdbRenderOptions(cmd, args->vdb);
}

} // namespace

std::function<void()>
addRenderCommand(CLI::App& app)
{
    auto args = std::make_shared<RenderArgs>();
    addRenderOptions(app, args);
    return [args] { run(*args); };
}

std::function<RenderJob()>
addRenderJobParser(CLI::App& app)
{
    auto args = std::make_shared<RenderArgs>();
    addRenderOptions(app, args);
    return [args] { return jobOf(*args); };
}

} // namespace zeta::cli
