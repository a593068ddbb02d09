#include "render/deep_pixel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeta {

namespace {

/// A sample being merged, in double.
struct Merged {
    double z0 = 0.0, z1 = 0.0, alpha = 0.0;
    openvdb::Vec3d C{0.0};
    int steps = 0;

    void add(const DeepStep& s)
    {
        if (steps == 0) z0 = s.z0;
        z1 = s.z1;
        C += (1.0 - alpha) * s.C;
        alpha = 1.0 - (1.0 - alpha) * (1.0 - s.alpha);
        ++steps;
    }
    DeepSample sample() const
    {
        return DeepSample{float(C[0]), float(C[1]), float(C[2]), float(alpha), float(z0), float(z1)};
    }
};

bool
addsNothing(const DeepStep& s)
{
    return s.alpha == 0.0 && s.C == openvdb::Vec3d(0.0);
}

} // namespace

void
mergeDeepSteps(const std::vector<DeepStep>& steps, int maxSamples, std::vector<DeepSample>& out)
{
    // The pixel's opacity, and the steps that add something.
    double T = 1.0;
    int kept = 0;
    for (const DeepStep& s : steps) {
        if (addsNothing(s)) continue;
        T *= 1.0 - s.alpha;
        ++kept;
    }
    if (kept == 0) return;
    const int budget = std::max(1, maxSamples);
    const bool eachStep = kept <= budget;
    const double share = (1.0 - T) / budget;
    const int stepsPerSample = (kept + budget - 1) / budget;
    // Why the depths are kept increasing in float: at large distances two step ends a float
    // apart would round together, and Z < ZBack must hold for every sample.
    float lastBack = -std::numeric_limits<float>::infinity();
    auto emit = [&](const Merged& m) {
        DeepSample d = m.sample();
        d.Z = std::max(d.Z, lastBack);
        if (!(d.ZBack > d.Z)) d.ZBack = std::nextafter(d.Z, std::numeric_limits<float>::infinity());
        lastBack = d.ZBack;
        out.push_back(d);
    };
    // Front to back: T in front of the current sample, and the samples made so far.
    double front = 1.0;
    int made = 0;
    Merged current;
    for (const DeepStep& s : steps) {
        if (addsNothing(s)) continue;
        if (current.steps > 0 && made + 1 < budget) {
            bool start = eachStep;
            if (!start && share > 0.0) {
                start = front * (1.0 - (1.0 - current.alpha) * (1.0 - s.alpha)) > share;
            } else if (!start) {
                start = current.steps >= stepsPerSample;
            }
            if (start) {
                emit(current);
                ++made;
                front *= 1.0 - current.alpha;
                current = Merged{};
            }
        }
        current.add(s);
    }
    emit(current);
}

} // namespace zeta
