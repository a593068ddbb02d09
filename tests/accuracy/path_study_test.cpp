/// @file path_study_test.cpp
/// @brief `zeta study --integrator path`: its runs, their errors falling as 1/sqrt(paths),
/// each run's own noise estimate near its true error, the march beside them, bad plans refused.

#include "support/input_error.h"
#include "support/test_volumes.h"
#include "zeta/path_study.h"

#include <gtest/gtest.h>

#include <string>

namespace zeta {
namespace path_study_test {

Scene
litSmoke()
{
    test::initOpenVdb();
    Scene s;
    s.volume.file = std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb";
    s.medium.sigmaA = openvdb::Vec3d(0.2);
    s.medium.sigmaS = openvdb::Vec3d(2.0);
    s.medium.source = openvdb::Vec3d(0.0);
    Light sun;
    sun.direction = openvdb::Vec3d(-1.0, 1.0, 1.0);
    sun.intensity = 6.0;
    s.lights = {sun};
    s.settings.width = 32;
    s.settings.height = 24;
    s.settings.background = openvdb::Vec3d(0.2);
    return s;
}

TEST(PathStudy, ErrorsFallWithPathsAndEachRunEstimatesItsOwn)
{
    PathStudyPlan plan;
    plan.spp = {4, 64};
    plan.referenceSpp = 1024;
    plan.repeats = 1;
    const PathStudyResult r = runPathStudy(litSmoke(), plan);
    ASSERT_EQ(r.rows.size(), 3u);
    EXPECT_EQ(r.rows[2].integrator, "march");
    // 16x the paths: a quarter of the error, as far as the reference's own noise lets it fall.
    EXPECT_LT(r.rows[1].rmse, 0.35 * r.rows[0].rmse);
    for (int k = 0; k < 2; ++k) {
        const double floor = r.referenceNoise;
        const double truth = std::sqrt(std::max(0.0, r.rows[k].rmse * r.rows[k].rmse - floor * floor));
        EXPECT_NEAR(r.rows[k].estimatedRmse, truth, 0.25 * truth) << r.rows[k].spp << " paths";
    }
    // Multiple scattering brightens the cloud: the march's single scattering is further off.
    EXPECT_GT(r.rows[2].rmse, r.rows[1].rmse);
    const std::string csv = pathStudyCsv(r);
    EXPECT_EQ(csv.substr(0, csv.find('\n')), kPathStudyCsvHeader);
}

TEST(PathStudy, BadPlansAreRefusedByName)
{
    PathStudyPlan plan;
    plan.spp = {};
    EXPECT_EQ(test::inputErrorOf([&] { validate(plan); }), "--spps: give at least one number of paths a pixel");
    plan.spp = {0};
    EXPECT_EQ(test::inputErrorOf([&] { validate(plan); }), "--spps 0: must be 1 to 1048576");
    plan.spp = {4};
    plan.referenceSpp = 0;
    EXPECT_EQ(test::inputErrorOf([&] { validate(plan); }), "--reference-spp 0: must be 1 to 1048576");
    plan.referenceSpp = 16;
    plan.repeats = 0;
    EXPECT_EQ(test::inputErrorOf([&] { validate(plan); }), "--repeats 0: must be 1 to 1000");
}

} // namespace path_study_test
} // namespace zeta
