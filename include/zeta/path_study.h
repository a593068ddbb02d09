#pragma once
/// @file path_study.h
/// @brief What the path integrator's noise costs in time: paths a pixel swept on one scene,
/// each timed and measured against a converged path-traced image, beside the march's
/// single-scattering image of the same scene (`zeta study --integrator path`).

#include "zeta/control.h"
#include "zeta/scene.h"

#include <string>
#include <vector>

namespace zeta {

/// @brief Which runs a path study makes: the scene's path tracing at each of @a spp paths a
/// pixel, and its march (the scene's own settings, single scattering), against a reference of
/// @a referenceSpp paths a pixel with another seed.
struct PathStudyPlan {
    std::vector<int> spp{1, 4, 16, 64, 256};
    int referenceSpp = 4096;
    int repeats = 3;  ///< renders timed a run, round robin; the median is kept
};

/// @brief One run: the integrator, its paths a pixel (0 for the march), its median time and
/// its error against the reference over the R, G and B of every pixel.
struct PathStudyRow {
    std::string integrator;     ///< "path" or "march"
    int spp = 0;
    int maxBounces = 0;         ///< 1 for the march: single scattering
    double medianSeconds = 0.0; ///< wall time of one render (setup + integration)
    double rmse = 0.0;
    double maxError = 0.0;
    /// The run's own noise estimate: the RMS over pixels and channels of the standard error its
    /// variance layer gives (0 for the march).
    double estimatedRmse = 0.0;
};

struct PathStudyResult {
    std::vector<PathStudyRow> rows;
    int referenceSpp = 0;
    double referenceSeconds = 0.0;
    /// The reference's own noise: the RMS of its standard error (what the runs' RMSE includes
    /// once squared and summed with theirs).
    double referenceNoise = 0.0;
    int repeats = 0;
    std::string label;
    std::vector<std::string> warnings;
};

/// @brief Throws InputError naming the first impossible part of @a plan (`--spps`,
/// `--reference-spp`, `--repeats`).
void validate(const PathStudyPlan& plan);

/// @brief Render the reference, then every run @a plan.repeats times, round robin.
/// @param scene the volume it loads, its medium, lights, camera, image and the path
///        settings (max bounces, seed); spp replaced run by run.
/// @throw InputError for a volume that does not load, a scene path tracing refuses, or a bad
///        plan, before anything is rendered.
PathStudyResult runPathStudy(const Scene& scene, const PathStudyPlan& plan, const ProgressCallback& progress = {});

/// The header line of pathStudyCsv(), without the newline.
inline constexpr const char* kPathStudyCsvHeader =
    "integrator,spp,max_bounces,median_seconds,rmse,max_error,estimated_rmse,reference_spp,repeats";

/// One line a run under kPathStudyCsvHeader.
std::string pathStudyCsv(const PathStudyResult& result);

/// The rows as a Markdown table.
std::string pathStudyMarkdown(const PathStudyResult& result);

} // namespace zeta
