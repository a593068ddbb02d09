/// @file main.cpp
/// @brief A pipeline script in C++: render a grid made in memory with a progress callback,
/// cancel a second render part-way, write the first one's EXR with an AOV.
///
/// Usage: pipeline OUT.exr

#include <zeta/zeta.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <atomic>
#include <cstdio>
#include <iostream>

int
main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: pipeline OUT.exr\n";
        return 2;
    }
    openvdb::initialize();
    // A fog sphere built in memory, as a DCC would hand it over: no file round trip.
    auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(20.0f, openvdb::Vec3f(0.0f), 0.5f);
    openvdb::tools::sdfToFogVolume(*sphere);

    zeta::RenderJob job;  // the CLI's defaults: emission-absorption, 640x480
    job.scene.settings.width = 320;
    job.scene.settings.height = 240;
    job.scene.settings.aovs = {"transmittance"};
    job.scene.settings.threads = 2;
    try {
        std::atomic<int> lastPercent{-1};
        const zeta::RenderControl progress([&](double f) {
            const int percent = int(f * 100.0);
            if (percent % 25 == 0 && lastPercent.exchange(percent) != percent) std::printf("progress %d%%\n", percent);
        });
        const zeta::RenderOutput out = zeta::render(zeta::VolumeGrids{sphere}, job, progress);
        zeta::writeOutputs(out, {zeta::Output{argv[1], {"transmittance"}}});
        std::printf("rendered %dx%d, %llu samples, alpha at the centre %.4f\n", out.image.width, out.image.height,
                    static_cast<unsigned long long>(out.stats.samples), out.image.pixel(160, 120)[3]);

        // Cancel a second, heavier render from its own progress callback once it is a tenth done.
        job.scene.settings.stepVoxels = 0.05;
        zeta::CancelToken token;
        const zeta::RenderControl cancelling([&](double f) { if (f > 0.1) token.cancel(); }, &token);
        zeta::render(zeta::VolumeGrids{sphere}, job, cancelling);
        std::printf("not cancelled\n");
        return 1;
    } catch (const zeta::RenderCancelled&) {
        std::printf("cancelled\n");
        return 0;
    } catch (const zeta::InputError& e) {
        std::cerr << "pipeline: " << e.what() << "\n";
        return 2;
    }
}
