#include "zeta/path_study.h"

#include "accuracy/study_timing.h"
#include "core/format.h"
#include "core/stopwatch.h"
#include "render/renderer.h"
#include "zeta/error.h"
#include "zeta/limits.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace zeta {

namespace {

/// RMS and largest |difference| over the R, G and B of every pixel. Why not alpha: a path's
/// alpha is the share of paths whose first flight collided, a noise of its own that the
/// colour does not have.
std::pair<double, double>
rgbError(const Image& a, const Image& b)
{
    double sum = 0.0, worst = 0.0;
    const std::size_t pixels = a.rgba.size() / 4;
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int ch = 0; ch < 3; ++ch) {
            const double d = double(a.rgba[4 * p + ch]) - b.rgba[4 * p + ch];
            sum += d * d;
            worst = std::max(worst, std::abs(d));
        }
    }
    return {std::sqrt(sum / double(3 * pixels)), worst};
}

/// The RMS of the standard error the variance layer gives, over pixels and channels.
double
noiseOf(const Image& image)
{
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& [name, values] : image.layers) {
        if (name.rfind("variance.", 0) != 0) continue;
        for (const float v : values) sum += double(v);
        n += values.size();
    }
    return n > 0 ? std::sqrt(sum / double(n)) : 0.0;
}

} // namespace

void
validate(const PathStudyPlan& plan)
{
    if (plan.spp.empty()) throw InputError("--spps: give at least one number of paths a pixel");
    for (int n : plan.spp) {
        if (n < 1 || n > kMaxPathSamples) throw InputError("--spps " + str(n) + ": must be 1 to " + str(kMaxPathSamples));
    }
    if (plan.referenceSpp < 1 || plan.referenceSpp > kMaxPathSamples) {
        throw InputError("--reference-spp " + str(plan.referenceSpp) + ": must be 1 to " + str(kMaxPathSamples));
    }
    if (plan.repeats < 1 || plan.repeats > kMaxStudyRepeats) {
        throw InputError("--repeats " + str(plan.repeats) + ": must be 1 to " + str(kMaxStudyRepeats));
    }
}

PathStudyResult
runPathStudy(const Scene& scene, const PathStudyPlan& plan, const ProgressCallback& progress)
{
    validate(plan);
    RenderSettings base = scene.settings;
    base.integrator = Integrator::Path;
    base.aovs = {"variance"};
    base.crop.reset();
    validate(base);
    const VolumeScene volume = VolumeScene::load(scene);

    PathStudyResult result;
    result.label = volume.density.label();
    result.repeats = plan.repeats;
    result.referenceSpp = plan.referenceSpp;
    noteLoading(volume.density, result.warnings);
    std::vector<RenderSettings> settings;
    for (int spp : plan.spp) {
        settings.push_back(base);
        settings.back().path.spp = spp;
        result.rows.push_back({"path", spp, base.path.maxBounces});
    }
    RenderSettings march = base;
    march.integrator = Integrator::March;
    march.aovs.clear();
    settings.push_back(march);
    result.rows.push_back({"march", 0, 1});

    // Progress in paths: the reference's, then each run's per repeat (the march as one path).
    double total = plan.referenceSpp, done = 0.0;
    for (int spp : plan.spp) total += double(plan.repeats) * spp;
    total += plan.repeats;
    auto meter = [&](double cost) -> RenderControl {
        RenderControl control;
        if (progress) control.progress = [&, cost, before = done](double f) { progress((before + cost * f) / total); };
        return control;
    };

    // The reference: its own seed, so no run shares its random streams.
    RenderSettings reference = base;
    reference.path.spp = plan.referenceSpp;
    reference.seed = base.seed + 1;
    const auto t0 = Clock::now();
    const RenderResult ref = render(volume, reference, meter(plan.referenceSpp));
    done += plan.referenceSpp;
    result.referenceSeconds = secondsSince(t0);
    result.referenceNoise = noiseOf(ref.image);

    std::vector<std::vector<double>> seconds(result.rows.size());
    for (int repeat = 0; repeat < plan.repeats; ++repeat) {
        for (std::size_t k = 0; k < result.rows.size(); ++k) {
            PathStudyRow& row = result.rows[k];
            const double cost = row.spp > 0 ? row.spp : 1.0;
            const RenderResult r = render(volume, settings[k], meter(cost));
            done += cost;
            seconds[k].push_back(r.stats.setupSeconds + r.stats.seconds);
            if (repeat > 0) continue;  // the image is the same on every repeat
            std::tie(row.rmse, row.maxError) = rgbError(r.image, ref.image);
            row.estimatedRmse = noiseOf(r.image);
        }
    }
    for (std::size_t k = 0; k < result.rows.size(); ++k) result.rows[k].medianSeconds = median(seconds[k]);
    return result;
}

std::string
pathStudyCsv(const PathStudyResult& result)
{
    std::ostringstream os;
    os << kPathStudyCsvHeader << "\n" << std::setprecision(6);
    for (const PathStudyRow& r : result.rows) {
        os << r.integrator << "," << r.spp << "," << r.maxBounces << "," << r.medianSeconds << "," << r.rmse << ","
           << r.maxError << "," << r.estimatedRmse << "," << result.referenceSpp << "," << result.repeats << "\n";
    }
    return os.str();
}

std::string
pathStudyMarkdown(const PathStudyResult& result)
{
    std::ostringstream os;
    os << "| integrator | paths a pixel | bounces | median time (s) | RMSE | its own estimate | max error |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const PathStudyRow& r : result.rows) {
        os << "| " << r.integrator << " | " << (r.spp > 0 ? std::to_string(r.spp) : "-") << " | " << r.maxBounces
           << " | " << std::setprecision(3) << r.medianSeconds << " | " << std::scientific << std::setprecision(2)
           << r.rmse << " | ";
        if (r.spp > 0) {
            os << r.estimatedRmse;
        } else {
            os << "-";
        }
        os << " | " << r.maxError << std::defaultfloat
           << " |\n";
    }
    return os.str();
}

} // namespace zeta
