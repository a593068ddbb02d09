#include "render/deep_pixel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeta {

namespace {

/// A sample being merged, in double; its layers in a buffer of the merge's.
struct Merged {
    double z0 = 0.0, z1 = 0.0, alpha = 0.0;
    openvdb::Vec3d C{0.0};
    int steps = 0;

    void add(const DeepStep& s, const double* stepLayers, std::vector<double>& layers)
    {
        if (steps == 0) z0 = s.z0;
        z1 = s.z1;
        C += (1.0 - alpha) * s.C;
        for (std::size_t l = 0; l < layers.size(); ++l) layers[l] += (1.0 - alpha) * stepLayers[l];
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
    std::vector<float> none;
    mergeDeepSteps(DeepSteps{steps, {}, 0}, maxSamples, out, none);
}

void
mergeDeepSteps(const DeepSteps& recorded, int maxSamples, std::vector<DeepSample>& out, std::vector<float>& outLayers)
{
    const std::vector<DeepStep>& steps = recorded.steps;
    const std::size_t stride = recorded.stride;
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
    // At most a sample a kept step: one allocation each, not a vector's doublings.
    const std::size_t most = std::size_t(std::min(kept, budget));
    out.reserve(out.size() + most);
    outLayers.reserve(outLayers.size() + most * stride);
    const double share = (1.0 - T) / budget;
    const int stepsPerSample = (kept + budget - 1) / budget;
    // Why the depths are kept increasing in float: at large distances two step ends a float
    // apart would round together, and Z < ZBack must hold for every sample.
    float lastBack = -std::numeric_limits<float>::infinity();
    std::vector<double> layers(stride, 0.0);
    auto emit = [&](const Merged& m) {
        DeepSample d = m.sample();
        d.Z = std::max(d.Z, lastBack);
        if (!(d.ZBack > d.Z)) d.ZBack = std::nextafter(d.Z, std::numeric_limits<float>::infinity());
        lastBack = d.ZBack;
        out.push_back(d);
        for (double& v : layers) {
            outLayers.push_back(float(v));
            v = 0.0;
        }
    };
    // Front to back: T in front of the current sample, and the samples made so far.
    double front = 1.0;
    int made = 0;
    Merged current;
    for (std::size_t k = 0; k < steps.size(); ++k) {
        const DeepStep& s = steps[k];
        if (addsNothing(s)) continue;
        if (current.steps > 0 && made + 1 < budget) {
            bool start = eachStep;
            if (!start && share > 0.0) {
                // Whether this step takes the pixel's opacity past the next multiple of the
                // share: each sample then holds at most one share and its first step's.
                const double before = 1.0 - front * (1.0 - current.alpha);
                const double after = 1.0 - front * (1.0 - current.alpha) * (1.0 - s.alpha);
                start = std::floor(after / share) > std::floor(before / share);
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
        current.add(s, recorded.layers.data() + k * stride, layers);
    }
    emit(current);
}

std::vector<std::string>
deepLayerNames(const RenderSettings& s, std::size_t lights)
{
    auto wants = [&](const char* aov) { return std::find(s.aovs.begin(), s.aovs.end(), aov) != s.aovs.end(); };
    std::vector<std::string> names;
    auto addRgb = [&](const std::string& layer) {
        for (const char* ch : {"R", "G", "B"}) names.push_back(layer + "." + ch);
    };
    if (wants("emission")) addRgb("emission");
    if (wants("scatter")) {
        addRgb("scatter");
        if (lights > 1) {
            for (std::size_t l = 0; l < lights; ++l) addRgb("scatter_light" + std::to_string(l));
        }
    }
    return names;
}

} // namespace zeta
