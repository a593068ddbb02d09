#include "cli/stats_report.h"

#include "zeta/limits.h"

#include <iomanip>
#include <iostream>

namespace zeta::cli {

void
printStats(const RenderOutput& r)
{
    const RenderStats& s = r.stats;
    std::cout << std::fixed << std::setprecision(3);
    std::cout << "grid        " << r.label << "\n";
    if (!s.effects.empty()) std::cout << "effects     " << s.effects << "\n";
    if (!s.kernel.empty()) std::cout << "kernel      " << s.kernel << "\n";
    if (r.camera) std::cout << "camera      " << r.camera->describe() << "\n";
    std::cout << "rays        " << s.rays << " (" << s.raysHit << " enter the volume)\n"
              << "samples     " << s.samples << " primary, " << s.shadowSamples << " shadow\n"
              << "spans       " << s.spans << "\n";
    if (s.kernel.rfind("path tracing", 0) == 0) {
        std::cout << "paths       " << s.rays << ", " << s.scatterings << " scatterings, " << s.majorantViolations
                  << " samples above their majorant";
        if (s.pixelsAboveTolerance > 0) std::cout << ", " << s.pixelsAboveTolerance << " pixels above the tolerance";
        std::cout << "\n";
    }
    std::cout
              << "skipped     " << std::setprecision(1) << 100.0 * s.skippedFraction()
              << "% of the ray length inside the volume's box\n"
              << "terminated  " << s.terminated << " rays (transmittance below the cut-off)\n"
              << "capped      " << s.cappedRays << " rays at " << kMaxRaySamples << " samples (the per-ray cap)\n"
              // A tenth of a millisecond: the render phase of a small frame is tens of them.
              << std::setprecision(4) << "setup       " << s.setupSeconds << " s\n"
              << "integrate   " << s.seconds << " s on " << s.threads << (s.threads == 1 ? " thread\n" : " threads\n")
              << "rate        " << std::setprecision(1) << s.samplesPerSecond() / 1e6 << " M samples/s\n";
    const auto mib = [](std::uint64_t b) { return double(b) / double(1 << 20); };
    std::cout << std::setprecision(1) << "side data   " << mib(s.sideBytes()) << " MiB: span mask " << mib(s.maskBytes)
              << ", bricks " << mib(s.brickBytes) << " (" << s.bricksFilled << " of " << s.bricksIndexed
              << " filled), dense " << mib(s.denseBytes) << ", shadow caches " << mib(s.shadowCacheBytes)
              << ", shadow maps " << mib(s.shadowMapBytes) << ", majorants " << mib(s.majorantBytes) << "\n";
    if (r.reference) {
        std::cout << std::scientific << std::setprecision(3) << "reference   step " << std::defaultfloat
                  << r.reference->stepVoxels << " voxels (" << (r.reference->converged ? "converged" : "not converged")
                  << ": the last halving changed a pixel by " << std::scientific << r.reference->lastChange << ")\n";
    }
    std::cout << std::fixed << std::setprecision(3) << "total       " << r.seconds << " s\n";
    if (r.error) {
        const ErrorSummary& e = *r.error;
        std::cout << std::scientific << std::setprecision(3) << "error       estimated max " << e.maxError
                  << ", rms " << e.rmsError << " (Richardson, order " << e.order << ", step " << std::defaultfloat
                  << e.stepVoxels << " voxels, " << e.renders << " renders)\n";
    }
}

} // namespace zeta::cli
