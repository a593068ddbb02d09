#include "accuracy/accuracy_study.h"

#include "accuracy/error_estimate.h"
#include "accuracy/reference.h"
#include "accuracy/study_timing.h"
#include "core/stopwatch.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/image_difference.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace zeta {

namespace {

/// The CSV's name of a shadow mode; empty for a scene without lights.
std::string
shadowsName(const std::optional<ShadowMode>& shadows)
{
    if (!shadows) return "";
    return std::string(nameOf(*shadows));
}

} // namespace

namespace {

/// Significant digits of times and errors in the CSV.
constexpr int kCsvDigits = 6;
/// Significant digits of a step in the CSV (enough for any step typed on the command line).
constexpr int kStepDigits = 10;
/// Significant digits of times in the Markdown table.
constexpr int kTableTimeDigits = 3;
/// Digits after the point of errors in the Markdown table (scientific notation).
constexpr int kTableErrorDecimals = 2;

/// For the progress estimate only: cells a ray crosses per voxel of its length, exact rule.
constexpr double kExactRuleCellsPerVoxel = 2.0;
/// For the progress estimate only: the trilinear reference halves its step down to about
/// kReferenceStepEstimate voxels (the finest renderReference() tries; float images rarely
/// converge sooner), so it costs about kReferenceCostInRenders renders at that step.
constexpr double kReferenceCostInRenders = 2.0;
constexpr double kReferenceStepEstimate = 1.0 / 512.0;
/// For the progress estimate only: renders of one sample per voxel one renderToTolerance() costs.
constexpr double kToleranceCostInRenders = 16.0;
/// The step, in voxels, renderToTolerance() starts each tolerance of the sweep from.
constexpr double kToleranceStartStep = 1.0;


/// Rules that take point samples on the step lattice, in the order a study runs them.
constexpr Quadrature kSteppedRules[] = {Quadrature::Riemann, Quadrature::Max, Quadrature::Linear};

double
finestStep(const StudyPlan& plan)
{
    return *std::min_element(plan.stepsVoxels.begin(), plan.stepsVoxels.end());
}

/// @a scene with the rule, opacity mode, table size and step of @a row.
RenderSettings
settingsFor(const RenderSettings& scene, const StudyRow& row)
{
    RenderSettings s = scene;
    s.quadrature = row.rule;
    s.zeta = row.zeta;
    if (row.zeta == ZetaMode::Table) s.tableSize = row.tableSize;
    if (row.stepVoxels > 0.0) s.stepVoxels = row.stepVoxels;
    if (row.shadows) {
        s.shadows = *row.shadows;
        s.shadowStepVoxels = row.stepVoxels;
    }
    return s;
}

/// Estimated cost of one render of @a row, in renders of one sample per voxel of ray length.
double
costOf(const StudyRow& row)
{
    if (row.rule == Quadrature::Exact) return kExactRuleCellsPerVoxel;
    // Exact shadows march a shadow ray at the same step from every sample.
    if (row.shadows == ShadowMode::Exact) return 1.0 / (row.stepVoxels * row.stepVoxels);
    return 1.0 / row.stepVoxels;
}

/// @brief Turns the per-render progress of the renderer into the fraction of the whole study.
/// @details Work is counted in units of costOf(); the callbacks it hands out are thread-safe.
class WorkMeter {
public:
    WorkMeter(double total, const ProgressCallback& progress) : mTotal(total), mProgress(progress) {}

    /// The callback for the next render, of estimated cost @a cost.
    ProgressCallback next(double cost) const
    {
        if (!mProgress) return {};
        const double done = mDone, total = mTotal;
        const ProgressCallback& progress = mProgress;
        return [done, cost, total, &progress](double f) { progress(std::min(1.0, (done + cost * f) / total)); };
    }
    /// Counts a finished render of estimated cost @a cost.
    void finish(double cost) { mDone += cost; }

private:
    double mTotal;
    double mDone = 0.0;
    const ProgressCallback& mProgress;
};

std::string
general(double v, int digits)
{
    std::ostringstream os;
    os << std::setprecision(digits) << v;
    return os.str();
}

std::string
scientific(double v, int decimals)
{
    std::ostringstream os;
    os << std::scientific << std::setprecision(decimals) << v;
    return os.str();
}

} // namespace

std::string
stepText(double stepVoxels)
{
    if (stepVoxels <= 0.0) return "-";
    const double inverse = 1.0 / stepVoxels;
    if (stepVoxels < 1.0 && inverse == std::round(inverse)) return "1/" + general(inverse, kStepDigits);
    return general(stepVoxels, kStepDigits);
}

void
validate(const StudyPlan& plan)
{
    if (plan.stepsVoxels.empty()) throw InputError("--steps: give at least one step");
    for (double step : plan.stepsVoxels) {
        if (!(step > 0.0) || !std::isfinite(step)) {
            throw InputError("--steps: " + general(step, kStepDigits) + " is not a step > 0 (in voxels)");
        }
    }
    if (plan.repeats < 1 || plan.repeats > kMaxStudyRepeats) {
        throw InputError("--repeats " + std::to_string(plan.repeats) + ": must be 1 to " + std::to_string(kMaxStudyRepeats));
    }
    if (plan.tolerances.empty()) throw InputError("--tolerances: give at least one tolerance");
    for (double tolerance : plan.tolerances) {
        if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
            throw InputError("--tolerances: " + general(tolerance, kStepDigits) + " is not a tolerance > 0");
        }
    }
}

std::vector<StudyRow>
plannedRuns(const StudyPlan& plan, SamplerKind sampler, bool lit)
{
    validate(plan);
    std::vector<StudyRow> rows;
    if (lit) {
        for (const ShadowMode shadows : {ShadowMode::Exact, ShadowMode::Cache, ShadowMode::Map}) {
            for (double step : plan.stepsVoxels) {
                StudyRow row{Quadrature::Riemann, ZetaMode::Table, RenderSettings{}.tableSize, step};
                row.shadows = shadows;
                rows.push_back(row);
            }
        }
        return rows;
    }
    const double finest = finestStep(plan);
    for (Quadrature rule : kSteppedRules) {
        for (int size : plan.tableSizes) {
            for (double step : plan.stepsVoxels) rows.push_back({rule, ZetaMode::Table, size, step});
        }
        for (int size : plan.finestStepTableSizes) {
            if (std::find(plan.tableSizes.begin(), plan.tableSizes.end(), size) == plan.tableSizes.end()) {
                rows.push_back({rule, ZetaMode::Table, size, finest});
            }
        }
        for (double step : plan.stepsVoxels) rows.push_back({rule, ZetaMode::Exact, 0, step});
    }
    if (sampler == SamplerKind::Nearest) rows.push_back({Quadrature::Exact, ZetaMode::Exact, 0, 0.0});
    return rows;
}

StudyResult
runStudy(const VolumeScene& volume, const RenderSettings& scene, const StudyPlan& plan,
         const ProgressCallback& progress)
{
    StudyResult result;
    const bool lit = volume.effects().lights;
    result.rows = plannedRuns(plan, scene.sampler, lit);
    result.repeats = plan.repeats;

    // Every run's settings are checked before the first render, so a bad one costs nothing.
    std::vector<RenderSettings> settings;
    double total = scene.sampler == SamplerKind::Nearest ? kExactRuleCellsPerVoxel
                                                         : kReferenceCostInRenders / kReferenceStepEstimate;
    const double referenceCost = total;
    for (const StudyRow& row : result.rows) {
        settings.push_back(settingsFor(scene, row));
        validate(settings.back());
        total += plan.repeats * costOf(row);
    }
    const StudyRow toleranceRun{Quadrature::Riemann, ZetaMode::Table, RenderSettings{}.tableSize, kToleranceStartStep};
    const RenderSettings toleranceSettings = settingsFor(scene, toleranceRun);
    validate(toleranceSettings);
    total += kToleranceCostInRenders * plan.tolerances.size();
    WorkMeter meter(total, progress);

    const auto t0 = Clock::now();
    const ReferenceResult reference = renderReference(volume, scene, meter.next(referenceCost));
    meter.finish(referenceCost);
    const EffectSet effects = volume.effects();
    const bool greyConstantSource = !effects.chromatic && !effects.emission && !effects.transfer && !lit;
    result.reference = {!greyConstantSource                      ? Quadrature::Riemann
                        : scene.sampler == SamplerKind::Nearest ? Quadrature::Exact
                                                                : Quadrature::Linear,
                        reference.stepVoxels, reference.lastChange, reference.converged, secondsSince(t0)};

    // Round robin, every run once per round: a machine that slows down or speeds up during
    // the study shifts every run's median alike instead of only the runs timed meanwhile.
    std::vector<std::vector<double>> seconds(result.rows.size());
    for (int repeat = 0; repeat < plan.repeats; ++repeat) {
        for (std::size_t k = 0; k < result.rows.size(); ++k) {
            StudyRow& row = result.rows[k];
            const RenderResult r = render(volume, settings[k], meter.next(costOf(row)));
            meter.finish(costOf(row));
            seconds[k].push_back(r.stats.setupSeconds + r.stats.seconds);
            if (repeat > 0) continue;  // the image is the same on every repeat
            const ImageDifference d = compareImages(r.image, reference.render.image);
            row.samples = r.stats.samples + r.stats.shadowSamples;
            row.rmse = d.rms;
            row.maxError = d.maxAbs;
        }
    }
    for (std::size_t k = 0; k < result.rows.size(); ++k) result.rows[k].medianSeconds = median(seconds[k]);
    markParetoFront(result.rows);

    for (double tolerance : plan.tolerances) {
        const auto start = Clock::now();
        const EstimatedRender e =
            renderToTolerance(volume, toleranceSettings, tolerance, meter.next(kToleranceCostInRenders));
        const double elapsed = secondsSince(start);
        meter.finish(kToleranceCostInRenders);
        const ImageDifference d = compareImages(e.render.image, reference.render.image);
        result.tolerance.push_back({tolerance, e.stepVoxels, e.maxError, d.maxAbs, d.rms, elapsed, e.renders});
    }
    return result;
}

void
markParetoFront(std::vector<StudyRow>& rows)
{
    for (StudyRow& r : rows) {
        r.pareto = std::isfinite(r.rmse) && std::none_of(rows.begin(), rows.end(), [&r](const StudyRow& o) {
            return std::isfinite(o.rmse) && o.medianSeconds <= r.medianSeconds && o.rmse <= r.rmse &&
                   (o.medianSeconds < r.medianSeconds || o.rmse < r.rmse);
        });
    }
}

std::string
studyCsv(const StudyResult& result)
{
    const std::string referenceStep =
        result.reference.stepVoxels > 0.0 ? general(result.reference.stepVoxels, kStepDigits) : "";
    std::ostringstream os;
    os << kStudyCsvHeader << "\n";
    for (const StudyRow& r : result.rows) {
        os << nameOf(r.rule) << "," << nameOf(r.zeta) << ","
           << (r.tableSize > 0 ? std::to_string(r.tableSize) : "") << ","
           << (r.stepVoxels > 0.0 ? general(r.stepVoxels, kStepDigits) : "") << "," << r.samples << ","
           << general(r.medianSeconds, kCsvDigits) << "," << general(r.rmse, kCsvDigits) << ","
           << general(r.maxError, kCsvDigits) << "," << (r.pareto ? 1 : 0) << "," << result.repeats << ","
           << referenceStep << "," << shadowsName(r.shadows) << "\n";
    }
    return os.str();
}

namespace {

/// @a text written atomically to @a path.
void
writeTextFile(const std::string& text, const std::string& path)
{
    writeAtomically(path, [&text, &path](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw InputError(path + ": cannot write");
    });
}

} // namespace

void
writeStudyCsv(const StudyResult& result, const std::string& path)
{
    writeTextFile(studyCsv(result), path);
}

std::string
studyMarkdown(const StudyResult& result)
{
    std::ostringstream os;
    os << "| rule | zeta | table | shadows | step (voxels) | samples | median time (s) | RMSE | max error | Pareto |\n"
       << "|---|---|---:|---|---:|---:|---:|---:|---:|:---:|\n";
    for (const StudyRow& r : result.rows) {
        os << "| " << nameOf(r.rule) << " | " << nameOf(r.zeta) << " | "
           << (r.tableSize > 0 ? std::to_string(r.tableSize) : "-") << " | "
           << (r.shadows ? shadowsName(r.shadows) : "-") << " | " << stepText(r.stepVoxels) << " | "
           << r.samples << " | " << general(r.medianSeconds, kTableTimeDigits) << " | "
           << scientific(r.rmse, kTableErrorDecimals) << " | " << scientific(r.maxError, kTableErrorDecimals) << " | "
           << (r.pareto ? "yes" : "") << " |\n";
    }
    return os.str();
}

std::string
toleranceCsv(const StudyResult& result)
{
    std::ostringstream os;
    os << kToleranceCsvHeader << "\n";
    for (const ToleranceRow& r : result.tolerance) {
        os << general(r.requested, kCsvDigits) << "," << general(r.stepVoxels, kStepDigits) << ","
           << general(r.estimatedMaxError, kCsvDigits) << "," << general(r.maxError, kCsvDigits) << ","
           << general(r.rmse, kCsvDigits) << "," << general(r.seconds, kCsvDigits) << "," << r.renders << "\n";
    }
    return os.str();
}

void
writeToleranceCsv(const StudyResult& result, const std::string& path)
{
    writeTextFile(toleranceCsv(result), path);
}

std::string
toleranceMarkdown(const StudyResult& result)
{
    std::ostringstream os;
    os << "| tolerance | step (voxels) | estimated max error | max error | RMSE | time (s) | renders |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const ToleranceRow& r : result.tolerance) {
        os << "| " << scientific(r.requested, kTableErrorDecimals) << " | " << stepText(r.stepVoxels) << " | "
           << scientific(r.estimatedMaxError, kTableErrorDecimals) << " | " << scientific(r.maxError, kTableErrorDecimals)
           << " | " << scientific(r.rmse, kTableErrorDecimals) << " | " << general(r.seconds, kTableTimeDigits) << " | "
           << r.renders << " |\n";
    }
    return os.str();
}

StudyResult
runStudy(const Scene& scene, const StudyPlan& plan, const ProgressCallback& progress)
{
    const VolumeScene volume = VolumeScene::load(scene);
    StudyResult result = runStudy(volume, scene.settings, plan, progress);
    result.label = volume.density.label();
    noteLoading(volume.density, result.warnings);
    if (volume.field) noteLoading(*volume.field, result.warnings);
    return result;
}

} // namespace zeta
