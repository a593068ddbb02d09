#include "render/kernel.h"


#include <cstring>
#include <string>

namespace zeta {

float*
KernelContext::layer(const char* name) const
{
    for (auto& [layerName, values] : image->layers) {
        if (layerName == name) return values.data();
    }
    return nullptr;
}

namespace detail {

AovLayers::AovLayers(const KernelContext& c)
{
    static const char* const channels[3] = {"R", "G", "B"};
    for (int ch = 0; ch < 3; ++ch) {
        T[ch] = c.layer(("transmittance." + std::string(channels[ch])).c_str());
        emission[ch] = c.layer(("emission." + std::string(channels[ch])).c_str());
        scatter[ch] = c.layer(("scatter." + std::string(channels[ch])).c_str());
    }
    depth = c.layer("depth.Z");
    depthMean = c.layer("depth_mean.Z");
    samples = c.layer("samples.Y");
    if (c.aovPerLight) {
        for (std::size_t l = 0; l < c.lights.size(); ++l) {
            for (int ch = 0; ch < 3; ++ch) {
                perLight.push_back(c.layer(("scatter_light" + std::to_string(l) + "." + channels[ch]).c_str()));
            }
        }
    }
}

} // namespace detail

} // namespace zeta
