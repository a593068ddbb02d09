/// @file deep_compositing.cpp
/// @brief OpenEXR's rules for deep pixels ("Interpreting Deep Pixels"): compositing front to
/// back, and cutting a volumetric sample at a depth.

#include "zeta/deep_image.h"

#include <algorithm>
#include <cmath>

namespace zeta {

namespace {

/// @brief The part of @a s in front of depth @a z (Z < z < ZBack): alpha 1 - (1 - A)^f over the
/// fraction f of its length, colour (and layers) scaled as alpha by @a scale; linear in f for A = 0.
DeepSample
cutAt(const DeepSample& s, double z, double& scale)
{
    const double f = (z - s.Z) / (double(s.ZBack) - s.Z);
    const double A = -std::expm1(f * std::log1p(-double(s.A)));
    scale = s.A > 0.0f ? A / s.A : f;
    return DeepSample{float(s.R * scale), float(s.G * scale), float(s.B * scale), float(A), s.Z, float(z)};
}

} // namespace

std::array<double, 4>
flattenDeep(const std::vector<DeepSample>& samples)
{
    std::array<double, 4> out{};
    for (const DeepSample& s : samples) {
        const double T = 1.0 - out[3];
        out[0] += T * s.R;
        out[1] += T * s.G;
        out[2] += T * s.B;
        out[3] += T * s.A;
    }
    return out;
}

std::vector<double>
flattenDeepLayers(const std::vector<DeepSample>& samples, const std::vector<float>& values, std::size_t layers)
{
    std::vector<double> out(layers, 0.0);
    double A = 0.0;
    for (std::size_t s = 0; s < samples.size(); ++s) {
        for (std::size_t l = 0; l < layers; ++l) out[l] += (1.0 - A) * values[s * layers + l];
        A += (1.0 - A) * samples[s].A;
    }
    return out;
}

std::vector<DeepSample>
holdOutBehind(const std::vector<DeepSample>& samples, double z)
{
    std::vector<DeepSample> front;
    for (const DeepSample& s : samples) {
        if (!(s.Z < z)) break;
        if (s.ZBack <= z) {
            front.push_back(s);
            continue;
        }
        double scale;
        front.push_back(cutAt(s, z, scale));
        break;
    }
    return front;
}

DeepSummary
summarizeDeep(const DeepImage& deep)
{
    DeepSummary s;
    s.pixels = deep.pixels.size();
    for (const std::vector<DeepSample>& samples : deep.pixels) {
        if (samples.empty()) continue;
        s.zMin = s.pixelsWithSamples == 0 ? samples.front().Z : std::min(s.zMin, double(samples.front().Z));
        s.zMax = std::max(s.zMax, double(samples.back().ZBack));
        ++s.pixelsWithSamples;
        s.samples += samples.size();
        s.mostSamples = std::max(s.mostSamples, samples.size());
    }
    return s;
}

Image
flattenDeepImage(const DeepImage& deep, std::optional<double> holdout)
{
    Image image(deep.displayWidth, deep.displayHeight, deep.window);
    image.metadata = deep.metadata;
    image.camera = deep.camera;
    const std::size_t L = deep.layers.size();
    for (const std::string& name : deep.layers) {
        image.layers.emplace_back(name, std::vector<float>(std::size_t(image.width) * image.height, 0.0f));
    }
    std::vector<float> values;
    for (int j = deep.window.y0; j < deep.window.y1; ++j) {
        for (int i = deep.window.x0; i < deep.window.x1; ++i) {
            const std::vector<DeepSample>& all = deep.at(i, j);
            const std::vector<float>& allValues = deep.layersAt(i, j);
            std::vector<DeepSample> samples = holdout ? holdOutBehind(all, *holdout) : all;
            // The layers of the samples kept, the straddling one's scaled as its colour.
            values.assign(allValues.begin(), allValues.begin() + std::ptrdiff_t(samples.size() * L));
            if (holdout && !samples.empty()) {
                const std::size_t last = samples.size() - 1;
                if (all[last].ZBack > *holdout) {
                    double scale;
                    cutAt(all[last], *holdout, scale);
                    for (std::size_t l = 0; l < L; ++l) values[last * L + l] = float(values[last * L + l] * scale);
                }
            }
            const std::array<double, 4> rgba = flattenDeep(samples);
            float* px = image.pixel(i, j);
            for (int c = 0; c < 4; ++c) px[c] = float(rgba[c]);
            const std::vector<double> layers = flattenDeepLayers(samples, values, L);
            for (std::size_t l = 0; l < L; ++l) image.layers[l].second[image.indexOf(i, j)] = float(layers[l]);
        }
    }
    return image;
}

} // namespace zeta
