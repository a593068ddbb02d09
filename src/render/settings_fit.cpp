#include "render/settings_fit.h"

#include "core/format.h"
#include "render/velocity_field.h"
#include "zeta/error.h"
#include "zeta/options.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace zeta {

bool
asksFor(const RenderSettings& s, const char* aov)
{
    for (const auto& a : s.aovs) {
        if (a == aov) return true;
    }
    return false;
}

/// The quadrature rules other than riemann integrate the grey constant-source model only.
void
checkRuleFits(const RenderSettings& s, const EffectSet& e)
{
    if (s.quadrature == Quadrature::Riemann) return;
    const bool greyConstantSource = !e.chromatic && !e.emission && !e.transfer && !e.lights;
    if (!greyConstantSource || !s.aovs.empty() || s.deep || s.motion.enabled) {
        throw InputError(std::string("--quadrature ") + std::string(nameOf(s.quadrature)) +
                         ": this rule is kept for the accuracy study's grey constant-source model; a scene with "
                         "lights, emission grids, a transfer function, RGB extinction, AOVs, a deep image or motion "
                         "blur renders with riemann");
    }
}

double
motionReach(const VolumeScene& scene, const RenderSettings& s)
{
    if (!s.motion.enabled || !scene.velocity) return 0.0;
    const double seconds = std::max(std::abs(s.motion.open), std::abs(s.motion.close)) / s.motion.fps;
    return maxSpeed(*scene.velocity) * seconds / scene.density.minVoxelSize();
}

/// What a motion-blurred render cannot do, refused by name.
void
checkMotionFits(const RenderSettings& s)
{
    if (!s.motion.enabled) return;
    if (s.shadows != ShadowMode::Exact) {
        throw InputError("--motion-blur with --shadows " + std::string(nameOf(s.shadows)) +
                         ": shadow caches and maps hold the medium at one time; use --shadows exact");
    }
    if (s.deep) {
        throw InputError("--motion-blur with --deep: a deep pixel of rays at many times is not made; render the "
                         "deep image without motion blur");
    }
    if (asksFor(s, "depth")) {
        throw InputError("--motion-blur with --aov depth: the rays of a blurred pixel have no one depth");
    }
}

/// A deep sample holds one opacity: RGB extinction would need one per channel.
void
checkDeepFits(const RenderSettings& s, const EffectSet& e, const VolumeScene& scene)
{
    if (!s.deep || !e.chromatic) return;
    const Medium& m = scene.medium;
    throw InputError("--deep: the extinction differs between R, G and B (" + str(m.sigmaA + m.sigmaS) +
                     "), and a deep sample holds one opacity; give the medium a grey extinction");
}

} // namespace zeta
