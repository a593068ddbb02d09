/// The accuracy study: the runs it plans, what it measures, the Pareto front, the CSV.

#include "accuracy/accuracy_study.h"
#include "support/test_volumes.h"
#include "zeta/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace zeta {
namespace accuracy_study_test {

/// A tiny study: 16x12 pixels, two steps, two tolerances, one render a run.
constexpr int kWidth = 16, kHeight = 12;
const std::vector<double> kSteps{1.0, 0.5};
/// Tolerances (max per-channel error, image units) of the tiny study's renderToTolerance() sweep.
const std::vector<double> kTolerances{1e-2, 1e-3};
/// The true max error may exceed the requested tolerance by this factor (the estimate is
/// Richardson's, not a bound).
constexpr double kTrueErrorSlack = 2.0;
/// Point-sample rules (riemann, max, linear) and opacity modes (table, exact) a study sweeps.
constexpr int kSteppedRules = 3, kZetaModes = 2;
/// Thin enough that the sphere is not opaque, so the steps' errors show everywhere.
constexpr double kExtinction = 0.3;
/// The exact rule against its own reference differs only by the early termination the
/// study's runs keep (T below 1e-6 is dropped) and float rounding.
constexpr double kExactRuleTolerance = 1e-5;

StudyPlan
tinyPlan()
{
    StudyPlan plan;
    plan.stepsVoxels = kSteps;
    plan.tolerances = kTolerances;
    plan.repeats = 1;
    return plan;
}

test::EaSettings
tinyScene(SamplerKind sampler)
{
    test::EaSettings s = test::smallSettings(kWidth, kHeight);
    s.extinction = kExtinction;
    s.sampler = sampler;
    return s;
}

DensityVolume
sphere()
{
    return test::volumeOf(test::fogSphere(8.0f, openvdb::Vec3f(0.0f)));
}

/// Rows of @a result with @a rule, @a zeta and @a tableSize (a study runs them in the order of its steps).
std::vector<StudyRow>
line(const StudyResult& result, Quadrature rule, ZetaMode zeta, int tableSize)
{
    std::vector<StudyRow> rows;
    std::copy_if(result.rows.begin(), result.rows.end(), std::back_inserter(rows), [&](const StudyRow& r) {
        return r.rule == rule && r.zeta == zeta && r.tableSize == tableSize;
    });
    return rows;
}

std::vector<std::string>
readLines(const std::string& path)
{
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

TEST(AccuracyStudy, PlansEveryRuleStepAndMode)
{
    const StudyPlan plan = tinyPlan();
    const std::size_t perRule = kSteps.size() * kZetaModes + plan.finestStepTableSizes.size();
    const std::vector<StudyRow> trilinear = plannedRuns(plan, SamplerKind::Trilinear);
    EXPECT_EQ(trilinear.size(), kSteppedRules * perRule);
    EXPECT_TRUE(std::none_of(trilinear.begin(), trilinear.end(),
                             [](const StudyRow& r) { return r.rule == Quadrature::Exact; }))
        << "the exact rule needs the nearest sampler";

    const std::vector<StudyRow> nearest = plannedRuns(plan, SamplerKind::Nearest);
    ASSERT_EQ(nearest.size(), kSteppedRules * perRule + 1);
    EXPECT_EQ(nearest.back().rule, Quadrature::Exact);
    EXPECT_EQ(nearest.back().stepVoxels, 0.0) << "the exact rule has no step";

    for (const StudyRow& r : nearest) {
        EXPECT_EQ(r.zeta == ZetaMode::Table, r.tableSize > 0);
        if (r.tableSize != test::EaSettings{}.tableSize && r.zeta == ZetaMode::Table) {
            EXPECT_EQ(r.stepVoxels, kSteps.back()) << "other table sizes run at the finest step only";
        }
    }
}

TEST(AccuracyStudy, TableSizeAlreadySweptIsNotRepeated)
{
    StudyPlan plan = tinyPlan();
    plan.finestStepTableSizes = {test::EaSettings{}.tableSize};
    EXPECT_EQ(plannedRuns(plan, SamplerKind::Trilinear).size(), kSteppedRules * kSteps.size() * kZetaModes);
}

TEST(AccuracyStudy, TrilinearRunsMeasureAndRiemannConverges)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Trilinear), tinyPlan());
    ASSERT_EQ(result.rows.size(), plannedRuns(tinyPlan(), SamplerKind::Trilinear).size());
    EXPECT_EQ(result.repeats, 1);
    EXPECT_EQ(result.reference.rule, Quadrature::Linear);
    EXPECT_GT(result.reference.stepVoxels, 0.0);
    EXPECT_GT(result.reference.seconds, 0.0);

    for (const StudyRow& r : result.rows) {
        EXPECT_GT(r.samples, 0u);
        EXPECT_GT(r.medianSeconds, 0.0);
        EXPECT_GT(r.rmse, 0.0) << "a stepped rule is not the converged reference";
        EXPECT_GE(r.maxError, r.rmse);
    }
    for (const ZetaMode zeta : {ZetaMode::Table, ZetaMode::Exact}) {
        const int size = zeta == ZetaMode::Table ? test::EaSettings{}.tableSize : 0;
        const std::vector<StudyRow> riemann = line(result, Quadrature::Riemann, zeta, size);
        ASSERT_EQ(riemann.size(), kSteps.size());
        EXPECT_EQ(riemann[0].stepVoxels, kSteps[0]);
        EXPECT_GT(riemann[1].samples, riemann[0].samples) << "a finer step takes more samples";
        EXPECT_LT(riemann[1].rmse, riemann[0].rmse) << "halving the step must lower the error";
        EXPECT_LT(riemann[1].maxError, riemann[0].maxError);
    }
}

TEST(AccuracyStudy, NearestRunsIncludeTheExactRule)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Nearest), tinyPlan());
    ASSERT_FALSE(result.rows.empty());
    EXPECT_EQ(result.reference.rule, Quadrature::Exact);
    EXPECT_EQ(result.reference.stepVoxels, 0.0);
    EXPECT_TRUE(result.reference.converged);
    const StudyRow& exact = result.rows.back();
    ASSERT_EQ(exact.rule, Quadrature::Exact);
    EXPECT_GT(exact.samples, 0u);
    EXPECT_LE(exact.maxError, kExactRuleTolerance);
    EXPECT_TRUE(exact.pareto) << "nothing is more accurate than the exact rule";
}

TEST(AccuracyStudy, ParetoFrontIsTheUndominatedRuns)
{
    std::vector<StudyRow> rows(5);
    const double seconds[] = {1.0, 2.0, 3.0, 3.0, 0.5};
    const double rmse[] = {0.1, 0.01, 0.05, 0.01, 1.0};
    for (std::size_t k = 0; k < rows.size(); ++k) {
        rows[k].medianSeconds = seconds[k];
        rows[k].rmse = rmse[k];
    }
    markParetoFront(rows);
    EXPECT_TRUE(rows[0].pareto);
    EXPECT_TRUE(rows[1].pareto);
    EXPECT_FALSE(rows[2].pareto) << "slower and less accurate than run 1";
    EXPECT_FALSE(rows[3].pareto) << "as accurate as run 1, slower";
    EXPECT_TRUE(rows[4].pareto) << "the fastest run is always on the front";
}

TEST(AccuracyStudy, FrontOfARealStudyIsUndominated)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Trilinear), tinyPlan());
    const auto fastest = std::min_element(result.rows.begin(), result.rows.end(), [](const auto& a, const auto& b) {
        return a.medianSeconds < b.medianSeconds;
    });
    // The most accurate run, the fastest of them if several tie.
    const auto best = std::min_element(result.rows.begin(), result.rows.end(), [](const auto& a, const auto& b) {
        return a.rmse < b.rmse || (a.rmse == b.rmse && a.medianSeconds < b.medianSeconds);
    });
    EXPECT_TRUE(fastest->pareto);
    EXPECT_TRUE(best->pareto);
    for (const StudyRow& r : result.rows) {
        if (!r.pareto) continue;
        for (const StudyRow& o : result.rows) {
            EXPECT_FALSE(o.medianSeconds < r.medianSeconds && o.rmse < r.rmse) << "a front run is dominated";
        }
    }
}

TEST(AccuracyStudy, CsvHasHeaderAndOneLineARun)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Nearest), tinyPlan());
    const std::string path = test::scratchFolder() + "/study.csv";
    writeStudyCsv(result, path);
    const std::vector<std::string> lines = readLines(path);
    ASSERT_EQ(lines.size(), result.rows.size() + 1);
    EXPECT_EQ(lines[0], kStudyCsvHeader);
    EXPECT_EQ(lines[0].rfind("rule,zeta,table_size,step_voxels,samples,median_seconds,rmse,max_error", 0), 0u);
    const auto columns = std::count(lines[0].begin(), lines[0].end(), ',');
    for (std::size_t k = 1; k < lines.size(); ++k) {
        EXPECT_EQ(std::count(lines[k].begin(), lines[k].end(), ','), columns) << lines[k];
    }
    EXPECT_EQ(lines[1].rfind("riemann,table,4096,1,", 0), 0u) << lines[1];
    EXPECT_EQ(lines.back().rfind("exact,exact,,,", 0), 0u) << "no table and no step for the exact rule: "
                                                            << lines.back();
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
        EXPECT_EQ(e.path().filename(), "study.csv") << "the atomic write left " << e.path();
    }
}

TEST(AccuracyStudy, MarkdownHasARowARun)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Nearest), tinyPlan());
    const std::string md = studyMarkdown(result);
    EXPECT_EQ(std::size_t(std::count(md.begin(), md.end(), '\n')), result.rows.size() + 2);
    EXPECT_EQ(md.rfind("| rule | zeta |", 0), 0u) << md;
    EXPECT_NE(md.find("| 1/2 |"), std::string::npos) << "steps below a voxel read as fractions\n" << md;
}

TEST(AccuracyStudy, ToleranceSweepMeetsWhatItIsAskedFor)
{
    const StudyResult result = runStudy(sphere(), tinyScene(SamplerKind::Trilinear), tinyPlan());
    ASSERT_EQ(result.tolerance.size(), kTolerances.size());
    for (std::size_t k = 0; k < kTolerances.size(); ++k) {
        const ToleranceRow& r = result.tolerance[k];
        EXPECT_EQ(r.requested, kTolerances[k]);
        EXPECT_GT(r.stepVoxels, 0.0);
        EXPECT_GT(r.renders, 0);
        EXPECT_GT(r.seconds, 0.0);
        EXPECT_LE(r.estimatedMaxError, r.requested) << "tolerance " << r.requested;
        EXPECT_LE(r.maxError, kTrueErrorSlack * r.requested) << "tolerance " << r.requested;
        EXPECT_GE(r.maxError, r.rmse);
    }

    const std::string path = test::scratchFolder() + "/tolerance.csv";
    writeToleranceCsv(result, path);
    const std::vector<std::string> lines = readLines(path);
    ASSERT_EQ(lines.size(), kTolerances.size() + 1);
    EXPECT_EQ(lines[0], kToleranceCsvHeader);
    EXPECT_EQ(lines[1].rfind("0.01,", 0), 0u) << lines[1];
    const std::string md = toleranceMarkdown(result);
    EXPECT_EQ(std::size_t(std::count(md.begin(), md.end(), '\n')), kTolerances.size() + 2) << md;
}

TEST(AccuracyStudy, BadPlansAreRefusedBeforeRendering)
{
    StudyPlan plan = tinyPlan();
    plan.repeats = 0;
    EXPECT_THROW(validate(plan), InputError);
    plan = tinyPlan();
    plan.stepsVoxels.clear();
    EXPECT_THROW(validate(plan), InputError);
    for (const double step : {0.0, -0.5, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
        plan = tinyPlan();
        plan.stepsVoxels.push_back(step);
        EXPECT_THROW(validate(plan), InputError) << step;
    }
    plan = tinyPlan();
    plan.tolerances.clear();
    EXPECT_THROW(validate(plan), InputError);
    for (const double tolerance : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
        plan = tinyPlan();
        plan.tolerances.push_back(tolerance);
        EXPECT_THROW(validate(plan), InputError) << tolerance;
    }
    plan = tinyPlan();
    plan.finestStepTableSizes = {0};
    EXPECT_THROW(runStudy(sphere(), tinyScene(SamplerKind::Trilinear), plan), InputError)
        << "a table size the renderer refuses";
}

} // namespace accuracy_study_test
} // namespace zeta
