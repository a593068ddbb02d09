#pragma once
/// @file accuracy_study.h
/// @brief What accuracy costs in time: every quadrature rule, step and opacity mode on one
/// scene, each timed and measured against the converged reference image.

#include "zeta/control.h"
#include "zeta/options.h"
#include "zeta/scene.h"
#include "zeta/settings.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief Which runs a study makes.
/// @details For each point-sample rule (riemann, max, linear): every step with
/// `--zeta table` at each of @a tableSizes and with `--zeta exact`; at the finest step also
/// `--zeta table` at each of @a finestStepTableSizes. With the nearest sampler, one run of
/// the step-free exact rule (which always evaluates exp).
struct StudyPlan {
    /// Steps, in voxels of the grid's shortest voxel edge: 2 down to 1/32, halving.
    std::vector<double> stepsVoxels{2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125};
    /// Table sizes (intervals) run at every step: the renderer's default.
    std::vector<int> tableSizes{RenderSettings{}.tableSize};
    /// Further table sizes (intervals) run only at the finest step. The table's relative
    /// error in 1 - zeta is about (x_max / size)^2 / 24 with x_max = sigma_t dt v_max, so it
    /// falls with the step as fast as the step's own error: only small tables show.
    std::vector<int> finestStepTableSizes{8, 64, 512};
    /// Renders timed per run; the median is kept.
    int repeats = 3;
    /// Tolerances (max per-channel error, in image units) asked of renderToTolerance() with
    /// riemann, table, starting at a step of 1 voxel: the error achieved against the error requested.
    std::vector<double> tolerances{1e-2, 1e-3, 1e-4, 1e-5};
};

/// @brief One run of a study: what was rendered, what it cost, how far it is from the reference.
struct StudyRow {
    Quadrature rule = Quadrature::Riemann;
    ZetaMode zeta = ZetaMode::Table;
    int tableSize = 0;           ///< intervals of the 1 - zeta table; 0 for zeta exact
    double stepVoxels = 0.0;     ///< step in voxels; 0 for the step-free exact rule
    /// Lit scenes: how shadows were found (their step is the primary step); unset without lights.
    std::optional<ShadowMode> shadows = std::nullopt;
    std::uint64_t samples = 0;   ///< density evaluations of one render (primary and shadow)
    double medianSeconds = 0.0;  ///< wall time of one render (setup + integration), median of the repeats
    double rmse = 0.0;           ///< RMS difference from the reference over every channel of every pixel
    double maxError = 0.0;       ///< largest |difference| from the reference over every channel of every pixel
    bool pareto = false;         ///< on the Pareto front: no other run is as fast and as accurate (RMSE), and better in one
};

/// @brief What the runs were measured against (see renderReference()).
struct StudyReference {
    Quadrature rule = Quadrature::Linear;
    double stepVoxels = 0.0;  ///< step it ended at, in voxels; 0 for the step-free exact rule
    double lastChange = 0.0;  ///< max per-channel change of its last step halving
    bool converged = false;
    double seconds = 0.0;     ///< wall time of renderReference()
};

/// @brief One render to a tolerance: what was asked, what renderToTolerance() chose, what it achieved.
struct ToleranceRow {
    double requested = 0.0;          ///< tolerance asked for: max per-channel error (image units)
    double stepVoxels = 0.0;         ///< step it chose, in voxels
    double estimatedMaxError = 0.0;  ///< its own Richardson estimate of the max per-channel error
    double maxError = 0.0;           ///< largest |difference| from the reference over every channel of every pixel
    double rmse = 0.0;               ///< RMS difference from the reference over every channel of every pixel
    double seconds = 0.0;            ///< wall time of the whole renderToTolerance() call
    int renders = 0;                 ///< renders it took
};

struct StudyResult {
    std::vector<StudyRow> rows;
    std::vector<ToleranceRow> tolerance;  ///< one a StudyPlan::tolerances entry, in its order
    StudyReference reference;
    int repeats = 0;
    std::string label;                  ///< the density grid: "file.vdb:name"
    std::vector<std::string> warnings;  ///< voxels --sanitize replaced
};

/// @brief Throws InputError naming the first impossible part of @a plan (`--steps`, `--repeats`,
/// `--tolerances`).
void validate(const StudyPlan& plan);

/// @brief The runs @a plan makes with @a sampler, in order, with only rule, zeta, table size
/// and step filled in.
/// With @a lit (a scene with lights) the rules other than riemann do not apply: the runs are
/// riemann with the table at every step, with exact shadows and with the shadow cache.
std::vector<StudyRow> plannedRuns(const StudyPlan& plan, SamplerKind sampler, bool lit = false);

/// @brief Render the reference, then each planned run @a plan.repeats times, round robin
/// (every run once, then every run again), keeping the median time and the first image's errors;
/// then renderToTolerance() once at each of @a plan.tolerances (riemann, table, from a 1 voxel step).
/// @param scene the volume it loads and everything but the rule, step and opacity mode:
///        medium, lights, camera, image size, sampler, threads (its settings' quadrature,
///        zeta, tableSize and stepVoxels are replaced run by run).
/// @param progress the fraction of the study's estimated work done; called from worker threads.
/// @throw InputError for a volume that does not load, invalid settings or plan, before
///        anything is rendered.
StudyResult runStudy(const Scene& scene, const StudyPlan& plan, const ProgressCallback& progress = {});

/// @brief Sets StudyRow::pareto on each row by (medianSeconds, rmse).
void markParetoFront(std::vector<StudyRow>& rows);

/// The header line of studyCsv(), without the newline. reference_step is in voxels, empty
/// for the step-free exact rule.
inline constexpr const char* kStudyCsvHeader =
    "rule,zeta,table_size,step_voxels,samples,median_seconds,rmse,max_error,pareto,repeats,reference_step,shadows";

/// @brief One line a run under kStudyCsvHeader; a step or table size that does not apply is empty.
std::string studyCsv(const StudyResult& result);

/// @brief studyCsv() written atomically to @a path.
/// @throw InputError naming the file if it cannot be written.
void writeStudyCsv(const StudyResult& result, const std::string& path);

/// @brief The rows as a Markdown table (steps as in stepText(), times in seconds).
std::string studyMarkdown(const StudyResult& result);

/// The header line of toleranceCsv(), without the newline: the tolerance and errors in image
/// units, the step in voxels, the time in seconds.
inline constexpr const char* kToleranceCsvHeader =
    "tolerance,step_voxels,estimated_max_error,max_error,rmse,seconds,renders";

/// @brief One line a StudyResult::tolerance row under kToleranceCsvHeader.
std::string toleranceCsv(const StudyResult& result);

/// @brief toleranceCsv() written atomically to @a path.
/// @throw InputError naming the file if it cannot be written.
void writeToleranceCsv(const StudyResult& result, const std::string& path);

/// @brief The tolerance rows as a Markdown table (steps as in stepText(), times in seconds).
std::string toleranceMarkdown(const StudyResult& result);

/// A step in voxels as the study prints it: "2", "1", "1/8" (a whole fraction), "0.3"; "-" for no step (0).
std::string stepText(double stepVoxels);

} // namespace zeta
