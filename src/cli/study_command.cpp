#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/progress_bar.h"
#include "cli/scene_options.h"
#include "zeta/accuracy_study.h"
#include "zeta/path_study.h"
#include "zeta/error.h"
#include "zeta/files.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

extern char** environ;

namespace zeta::cli {

namespace {

namespace fs = std::filesystem;

/// The study's image size: small enough that the whole sweep runs in minutes on 2 cores.
constexpr int kStudyWidth = 320, kStudyHeight = 240;
/// The plot script (tools/plot_study.py) exits with this when python3 lacks matplotlib.
constexpr int kPlotExitNoMatplotlib = 3;
/// What a shell-less spawn reports when the interpreter is not installed.
constexpr int kExitCommandNotFound = 127;
/// A child killed by signal S reports 128 + S, as a shell would.
constexpr int kExitSignalBase = 128;

/// The plot script, in the source tree the executable was built from.
const std::string kPlotScript = std::string(ZETA_TOOLS_DIR) + "/plot_study.py";
const std::string kPython = "python3";

/// Option values as typed; parsed strictly after CLI11 has split the command line.
struct StudyArgs {
    SceneArgs scene;
    std::string out, repeats, steps, tolerances;
    std::string integrator, spps, referenceSpp;
};

RenderSettings
studyDefaults()
{
    RenderSettings s;
    s.width = kStudyWidth;
    s.height = kStudyHeight;
    return s;
}

StudyPlan
toPlan(const StudyArgs& a)
{
    StudyPlan plan;
    constexpr int kAnyInt = std::numeric_limits<int>::max();  // the range is validate()'s job
    if (!a.repeats.empty()) plan.repeats = parseInt("--repeats", a.repeats, std::numeric_limits<int>::min(), kAnyInt);
    if (!a.steps.empty()) plan.stepsVoxels = parseNumberList("--steps", a.steps);
    if (!a.tolerances.empty()) plan.tolerances = parseNumberList("--tolerances", a.tolerances);
    validate(plan);
    return plan;
}

/// Refuses an --out that exists and is not a folder (before any work).
void
checkOutFolder(const std::string& dir)
{
    if (dir.empty()) throw InputError("--out: give a folder");
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError("--out " + dir + ": is a file, not a folder");
}

/// Creates --out if missing and checks that every output can be written into it.
void
prepareOutFolder(const std::string& dir, const std::vector<std::string>& outputs)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError("--out " + dir + ": cannot create the folder: " + ec.message());
    for (const std::string& path : outputs) checkWritable(path);
}

/// Thrown inside the atomic write of the plot when the script did not make one.
struct PlotFailure {
    std::string why;
    bool missingPackage = false;  ///< python3 or matplotlib is not installed
};

/// What tools/plot_study.py draws (its --mode): study.csv's RMSE against time, or
/// tolerance.csv's achieved error against requested tolerance.
const std::string kPlotModeStudy = "study";
const std::string kPlotModeTolerance = "tolerance";
const std::string kPlotModePath = "path";

/// @brief Runs `python3 tools/plot_study.py CSV OUT --title=TITLE --mode=MODE` (no shell) and waits.
/// @return its exit status, kExitCommandNotFound if python3 could not be started.
int
runPlotScript(const std::string& csv, const std::string& out, const std::string& title, const std::string& mode)
{
    std::vector<std::string> args{kPython, kPlotScript, csv, out, "--title=" + title, "--mode=" + mode};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    if (::posix_spawnp(&pid, kPython.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        return kExitCommandNotFound;
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    return WIFEXITED(status) ? WEXITSTATUS(status) : kExitSignalBase + WTERMSIG(status);
}

/// @brief Draws @a png from @a csv with tools/plot_study.py in @a mode, atomically.
/// @return false (after a warning on stderr) if no plot could be drawn.
bool
plot(const std::string& csv, const std::string& png, const std::string& title, const std::string& mode)
{
    try {
        writeAtomically(png, [&](const std::string& tmp) {
            std::error_code ec;
            if (!fs::is_regular_file(kPlotScript, ec)) throw PlotFailure{kPlotScript + " is missing"};
            const int status = runPlotScript(csv, tmp, title, mode);
            if (status == kExitCommandNotFound) throw PlotFailure{kPython + " is not installed", true};
            if (status == kPlotExitNoMatplotlib) throw PlotFailure{kPython + " cannot import matplotlib", true};
            if (status != 0) throw PlotFailure{kPlotScript + " failed with exit status " + std::to_string(status)};
            if (!fs::is_regular_file(tmp, ec)) throw PlotFailure{kPlotScript + " wrote no image"};
        });
    } catch (const PlotFailure& f) {
        std::cerr << "zeta: warning: no plot: " << f.why << "; " << csv << " is written, " << png << " is not"
                  << (f.missingPackage ? " (install python3-matplotlib, e.g. with tools/setup.sh)" : "") << "\n";
        return false;
    }
    return true;
}

void
printReference(const StudyReference& r)
{
    std::cout << "reference: " << nameOf(r.rule) << " rule, exact exp, no early termination";
    if (r.stepVoxels > 0.0) {
        std::cout << ", step " << stepText(r.stepVoxels) << " voxel (last halving changed a pixel channel by at most "
                  << std::setprecision(2) << std::scientific << r.lastChange << std::defaultfloat << ")";
    }
    std::cout << std::setprecision(3) << ", " << r.seconds << " s\n";
}

/// `zeta study --integrator path`: paths a pixel swept against a converged path-traced image.
void
runPathStudy(const StudyArgs& a, Scene scene)
{
    const auto t0 = std::chrono::steady_clock::now();
    if (!a.steps.empty() || !a.tolerances.empty()) {
        throw InputError(std::string(a.steps.empty() ? "--tolerances" : "--steps") +
                         " sweeps the march; --integrator path sweeps --spps");
    }
    PathStudyPlan plan;
    constexpr int kAnyInt = std::numeric_limits<int>::max();  // the range is validate()'s job
    if (!a.repeats.empty()) plan.repeats = parseInt("--repeats", a.repeats, -kAnyInt, kAnyInt);
    if (!a.spps.empty()) {
        plan.spp.clear();
        for (double n : parseNumberList("--spps", a.spps)) {
            if (n != std::floor(n) || !(std::abs(n) < 1e9)) throw InputError("--spps " + a.spps + ": must be whole numbers");
            plan.spp.push_back(int(n));
        }
    }
    if (!a.referenceSpp.empty()) plan.referenceSpp = parseInt("--reference-spp", a.referenceSpp, -kAnyInt, kAnyInt);
    validate(plan);
    validate(scene.settings);
    checkOutFolder(a.out);
    const std::string csv = (fs::path(a.out) / "path_study.csv").string();
    const std::string png = (fs::path(a.out) / "path_study.png").string();
    PathStudyResult result;
    {
        auto bar = std::make_shared<ProgressBar>();
        result = zeta::runPathStudy(scene, plan, [bar](double f) { bar->update(f); });
    }
    for (const std::string& w : result.warnings) std::cerr << "zeta: warning: " << w << "\n";
    prepareOutFolder(a.out, {csv, png});
    writeAtomically(csv, [&](const std::string& tmp) { std::ofstream(tmp) << pathStudyCsv(result); });
    const RenderSettings& s = scene.settings;
    const std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
    const bool plotted = plot(csv, png, result.label + ", " + size + ", path tracing", kPlotModePath);
    std::cout << "zeta study --integrator path: " << result.label << ", " << size << ", up to " << s.path.maxBounces
              << " bounces, median of " << plan.repeats << " renders a run\n"
              << "reference: " << result.referenceSpp << " paths a pixel (seed " << s.seed + 1 << "), "
              << std::setprecision(3) << result.referenceSeconds << " s, its own noise (RMS standard error) "
              << std::scientific << std::setprecision(2) << result.referenceNoise << std::defaultfloat << "\n\n"
              << pathStudyMarkdown(result) << "\n";
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "zeta: wrote " << csv << (plotted ? " " + png : "") << " (" << result.rows.size() << " runs, "
              << std::fixed << std::setprecision(1) << seconds << " s)\n";
}

void
run(const StudyArgs& a)
{
    const auto t0 = std::chrono::steady_clock::now();
    Scene sceneFile = sceneFromArgs(a.scene, studyDefaults());
    if (!a.integrator.empty()) sceneFile.settings.integrator = parseChoice<Integrator>("--integrator", a.integrator);
    if (sceneFile.settings.integrator == Integrator::Path) return runPathStudy(a, sceneFile);
    if (!a.spps.empty() || !a.referenceSpp.empty()) {
        throw InputError(std::string(a.spps.empty() ? "--reference-spp" : "--spps") + " is an option of --integrator path");
    }
    const RenderSettings& scene = sceneFile.settings;
    validate(scene);
    const StudyPlan plan = toPlan(a);
    checkOutFolder(a.out);
    const std::string csv = (fs::path(a.out) / "study.csv").string();
    const std::string png = (fs::path(a.out) / "study.png").string();
    const std::string toleranceCsvPath = (fs::path(a.out) / "tolerance.csv").string();
    const std::string tolerancePng = (fs::path(a.out) / "tolerance.png").string();

    StudyResult result;
    {
        auto bar = std::make_shared<ProgressBar>();
        result = runStudy(sceneFile, plan, [bar](double f) { bar->update(f); });
    }
    for (const std::string& w : result.warnings) std::cerr << "zeta: warning: " << w << "\n";
    prepareOutFolder(a.out, {csv, png, toleranceCsvPath, tolerancePng});
    if (!result.reference.converged) {
        std::cerr << "zeta: warning: the reference did not converge: halving the step to "
                  << stepText(result.reference.stepVoxels) << " voxel still changed a pixel by "
                  << result.reference.lastChange << "\n";
    }
    writeStudyCsv(result, csv);
    writeToleranceCsv(result, toleranceCsvPath);
    const std::string sampler(nameOf(scene.sampler));
    const std::string size = std::to_string(scene.width) + "x" + std::to_string(scene.height);
    const std::string title = result.label + ", " + size + ", " + sampler;
    const bool plotted = plot(csv, png, title, kPlotModeStudy);
    const bool plottedTolerance = plot(toleranceCsvPath, tolerancePng, title, kPlotModeTolerance);

    std::cout << "zeta study: " << result.label << ", " << size << ", " << sampler << " sampler, "
              << (plan.repeats == 1 ? "one render a run" : "median of " + std::to_string(plan.repeats) + " renders a run")
              << "\n";
    printReference(result.reference);
    std::cout << "\n" << studyMarkdown(result) << "\n";
    std::cout << "renderToTolerance: riemann rule, table, from a step of 1 voxel\n\n"
              << toleranceMarkdown(result) << "\n";
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "zeta: wrote " << csv << (plotted ? " " + png : "") << " " << toleranceCsvPath
              << (plottedTolerance ? " " + tolerancePng : "") << " (" << result.rows.size() << " runs, "
              << std::fixed << std::setprecision(1) << seconds << " s)\n";
}

} // namespace

std::function<void()>
addStudyCommand(CLI::App& app)
{
    auto args = std::make_shared<StudyArgs>();
    CLI::App* cmd = app.add_subcommand(
        "study", "What accuracy costs in time: every rule, step and opacity mode, timed and compared with the reference");
    addSceneOptions(cmd, args->scene, studyDefaults(), false);
    cmd->add_option("-o,--out,--output", args->out,
                    "Folder for study.csv, study.png, tolerance.csv and tolerance.png (created if missing)")
        ->required();
    std::string steps;
    for (double step : StudyPlan{}.stepsVoxels) steps += (steps.empty() ? "" : ",") + formatNumber(step);
    cmd->add_option("--steps", args->steps, "Steps to sweep, in voxels, comma-separated (default " + steps + ")");
    cmd->add_option("--repeats", args->repeats,
                    "Renders timed per run; the median is kept (default " + std::to_string(StudyPlan{}.repeats) + ")");
    std::string tolerances;
    for (double tolerance : StudyPlan{}.tolerances) {
        tolerances += (tolerances.empty() ? "" : ",") + formatNumber(tolerance);
    }
    cmd->add_option("--tolerances", args->tolerances,
                    "Tolerances (max per-channel error) to render to, comma-separated (default " + tolerances + ")");
    cmd->add_option("--integrator", args->integrator,
                    "march (default): sweep the march's rules and steps; path: sweep --spps against a converged path-"
                    "traced image, beside the march's single scattering (path_study.csv, path_study.png)")
        ->type_name(choiceType<Integrator>());
    std::string spps;
    for (int n : PathStudyPlan{}.spp) spps += (spps.empty() ? "" : ",") + std::to_string(n);
    cmd->add_option("--spps", args->spps, "--integrator path: paths a pixel to sweep (default " + spps + ")")
        ->type_name("N,...");
    cmd->add_option("--reference-spp", args->referenceSpp,
                    "--integrator path: paths a pixel of the converged reference (default " +
                        std::to_string(PathStudyPlan{}.referenceSpp) + ")")
        ->type_name("N");
    return [args] { run(*args); };
}

} // namespace zeta::cli
