/// @file render_api_test.cpp
/// @brief The library API of zeta/zeta.h: in-memory grids render as their files do and are
/// never modified, progress comes from the worker threads of the settings' arena, a raised
/// token stops a render within 100 ms, errors are exceptions naming what is wrong.

#include "support/test_volumes.h"
#include "support/time_scale.h"
#include "vdb_render/vdb_render_model.h"
#include "zeta/zeta.h"

#include <openvdb/openvdb.h>

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <atomic>
#include <iostream>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

namespace zeta::test {
namespace render_api_test {

using Clock = std::chrono::steady_clock;

/// The longest a raised token may take to stop a render (the bound, in a release build).
constexpr std::chrono::milliseconds kCancelBound{100 * test::kTimeScale};

RenderJob
smallJob(int width = 48, int height = 36)
{
    RenderJob job;
    job.scene.settings.width = width;
    job.scene.settings.height = height;
    return job;
}

/// A lit job heavy enough (exact shadows through a large sphere) to run for seconds.
RenderJob
heavyJob()
{
    RenderJob job = smallJob(400, 300);
    job.scene.medium.sigmaA = openvdb::Vec3d(0.2);
    job.scene.medium.sigmaS = openvdb::Vec3d(0.8);
    job.scene.medium.source = openvdb::Vec3d(0.0);
    job.scene.lights.push_back(Light{});
    job.scene.settings.shadowStepVoxels = 0.25;
    job.scene.settings.stepVoxels = 0.25;
    return job;
}

TEST(RenderApi, InMemoryGridRendersBitForBitAsItsFile)
{
    initOpenVdb();
    const std::string path = scratchFolder() + "/sphere.vdb";
    auto grid = fogSphere(12.0f, openvdb::Vec3f(1.0f, 2.0f, 3.0f), 0.5f);
    writeVdb(path, {grid});
    RenderJob job = smallJob();
    job.scene.volume.file = path;
    const RenderOutput fromFile = render(job);
    const RenderOutput fromMemory = render(VolumeGrids{grid}, job);
    ASSERT_EQ(fromFile.image.rgba.size(), fromMemory.image.rgba.size());
    EXPECT_EQ(fromFile.image.rgba, fromMemory.image.rgba);
    EXPECT_GT(fromMemory.stats.samples, 0u);
    EXPECT_NE(fromFile.label.find("sphere.vdb"), std::string::npos);
}

TEST(RenderApi, VdbRenderModelFromMemoryMatchesTheDirectCall)
{
    initOpenVdb();
    auto grid = fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f);
    const RenderJob job = vdbRenderJob(40, 30, openvdb::Vec3d(0.0, 0.0, 40.0));
    const RenderOutput out = render(VolumeGrids{grid}, job);
    EXPECT_EQ(out.image.rgba, renderVdbRenderModel(*grid, job.vdbRender).rgba);
    EXPECT_GT(out.stats.shadowSamples, 0u);
}

TEST(RenderApi, CallersGridIsNeverModified)
{
    // Sanitizing, a level-set conversion and a binding's transform all work on copies.
    initOpenVdb();
    auto grid = fogSphere(8.0f, openvdb::Vec3f(0.0f), 0.5f);
    const openvdb::Coord bad(0, 0, 0);
    grid->tree().setValue(bad, std::numeric_limits<float>::quiet_NaN());
    const openvdb::Mat4d before = grid->transform().baseMap()->getAffineMap()->getMat4();
    RenderJob job = smallJob();
    job.scene.volume.sanitize = true;
    job.scene.volume.transform = openvdb::Mat4d::identity();
    job.scene.volume.transform->setTranslation(openvdb::Vec3d(5.0, 0.0, 0.0));
    const RenderOutput out = render(VolumeGrids{grid}, job);
    ASSERT_EQ(out.warnings.size(), 1u);
    EXPECT_NE(out.warnings[0].find("rendered as 0"), std::string::npos) << out.warnings[0];
    EXPECT_TRUE(std::isnan(grid->tree().getValue(bad)));
    EXPECT_EQ(grid->transform().baseMap()->getAffineMap()->getMat4(), before);
}

TEST(RenderApi, ProgressComesFromTheArenaOfTheThreadCountAndReachesOne)
{
    initOpenVdb();
    auto grid = fogSphere(10.0f, openvdb::Vec3f(0.0f), 0.5f);
    for (int threads : {1, 2}) {
        RenderJob job = smallJob(80, 60);
        job.scene.settings.threads = threads;
        std::mutex m;
        double last = 0.0;
        int calls = 0, widest = 0;
        const RenderControl control([&](double f) {
            std::lock_guard<std::mutex> lock(m);
            last = std::max(last, f);
            ++calls;
            widest = std::max(widest, tbb::this_task_arena::max_concurrency());
        });
        render(VolumeGrids{grid}, job, control);
        EXPECT_EQ(last, 1.0) << threads << " threads";
        EXPECT_GT(calls, 1) << threads << " threads";
        EXPECT_EQ(widest, threads) << "progress ran outside the " << threads << "-thread arena";
    }
}

/// Renders @a job on another thread, raises the token once the render is under way, and
/// returns how long it took to stop; fails if the render finished instead.
template <typename RenderF>
std::chrono::milliseconds
timeToCancel(RenderF&& renderIt)
{
    CancelToken token;
    std::atomic<bool> started{false};
    const RenderControl control([&](double) { started = true; }, &token);
    std::atomic<bool> cancelledSeen{false}, finished{false};
    std::thread worker([&] {
        try {
            renderIt(control);
            finished = true;
        } catch (const RenderCancelled&) {
            cancelledSeen = true;
        }
    });
    while (!started && !finished) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const auto t0 = Clock::now();
    token.cancel();
    worker.join();
    const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
    EXPECT_FALSE(finished) << "the render ended before it could be cancelled: make it heavier";
    EXPECT_TRUE(cancelledSeen);
    std::cout << "[ cancel   ] stopped " << elapsed.count() << " ms after the token was raised" << std::endl;
    return elapsed;
}

TEST(RenderApi, CancelStopsARenderWithin100Milliseconds)
{
    initOpenVdb();
    auto grid = fogSphere(30.0f, openvdb::Vec3f(0.0f), 0.5f);
    const RenderJob job = heavyJob();
    const auto elapsed = timeToCancel([&](const RenderControl& c) { render(VolumeGrids{grid}, job, c); });
    EXPECT_LT(elapsed, kCancelBound);
}

TEST(RenderApi, CancelStopsTheVdbRenderModelWithin100Milliseconds)
{
    initOpenVdb();
    auto grid = fogSphere(30.0f, openvdb::Vec3f(0.0f), 0.5f);
    RenderJob job = vdbRenderJob(640, 480, openvdb::Vec3d(0.0, 0.0, 60.0));
    job.vdbRender.step = 0.1;
    job.vdbRender.shadowStep = 0.2;
    const auto elapsed = timeToCancel([&](const RenderControl& c) { render(VolumeGrids{grid}, job, c); });
    EXPECT_LT(elapsed, kCancelBound);
}

TEST(RenderApi, ATokenRaisedBeforeTheRenderStopsItAtOnce)
{
    initOpenVdb();
    auto grid = fogSphere(8.0f, openvdb::Vec3f(0.0f), 0.5f);
    CancelToken token;
    token.cancel();
    EXPECT_THROW(render(VolumeGrids{grid}, smallJob(), RenderControl({}, &token)), RenderCancelled);
    token.reset();
    EXPECT_NO_THROW(render(VolumeGrids{grid}, smallJob(), RenderControl({}, &token)));
}

TEST(RenderApi, ErrorsAreInputErrorsNamingFileGridOrOption)
{
    initOpenVdb();
    RenderJob job = smallJob();
    job.scene.volume.file = "/nonexistent/zeta_missing.vdb";
    try {
        render(job);
        FAIL() << "a missing file rendered";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("zeta_missing.vdb"), std::string::npos) << e.what();
    }
    auto grid = fogSphere(8.0f, openvdb::Vec3f(0.0f), 0.5f);
    job.scene.settings.stepVoxels = -1.0;
    try {
        render(VolumeGrids{grid}, job);
        FAIL() << "a negative step rendered";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--step"), std::string::npos) << e.what();
    }
    EXPECT_THROW(render(VolumeGrids{}, smallJob()), InputError);
    openvdb::Vec3SGrid::Ptr vectors = openvdb::Vec3SGrid::create();
    vectors->setName("velocity");
    try {
        render(VolumeGrids{vectors}, smallJob());
        FAIL() << "a vector grid rendered as density";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("velocity"), std::string::npos) << e.what();
    }
}

TEST(RenderApi, DefaultsAreTheCliDefaults)
{
    const RenderJob job;
    EXPECT_EQ(job.scene.settings.width, 640);
    EXPECT_EQ(job.scene.settings.height, 480);
    EXPECT_EQ(job.scene.settings.stepVoxels, 0.5);
    EXPECT_EQ(job.scene.medium.sigmaA, openvdb::Vec3d(1.0));
    EXPECT_EQ(job.scene.medium.source, openvdb::Vec3d(1.0));
    EXPECT_EQ(job.vdbRender.width, 1920);
    EXPECT_EQ(job.vdbRender.step, 1.0);
    EXPECT_EQ(job.model, Model::Zeta);
}

} // namespace render_api_test
} // namespace zeta::test
