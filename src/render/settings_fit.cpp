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

/// What path tracing and the march each cannot do, refused by name.
void
checkIntegratorFits(const RenderSettings& s, const EffectSet& e, const VolumeScene& scene)
{
    if (s.integrator == Integrator::March) {
        if (asksFor(s, "variance")) {
            throw InputError("--aov variance: the march is deterministic and has no sample variance; it is a layer of "
                             "--integrator path (the march's error estimate is --estimate-error)");
        }
        return;
    }
    const std::string what = "--integrator path";
    if (e.transfer) {
        throw InputError(what + ": a transfer function is the march's; path tracing takes the medium's absorption, "
                                "scattering and emission grids");
    }
    if (e.chromatic) {
        const Medium& m = scene.medium;
        throw InputError(what + ": the extinction differs between R, G and B (" + str(m.sigmaA + m.sigmaS) +
                         "); path tracing here tracks one extinction: give the medium a grey absorption + scattering "
                         "(a coloured albedo and colour grid are fine)");
    }
    if (s.motion.enabled) throw InputError(what + " with --motion-blur: motion blur is the march's; render the path without it");
    if (s.deep) throw InputError(what + " with --deep: deep samples are the march's; render the deep image with --integrator march");
    if (asksFor(s, "depth")) throw InputError(what + " with --aov depth: a path has no one depth; the layer is the march's");
    if (s.shadows != ShadowMode::Exact) {
        throw InputError(what + " with --shadows " + std::string(nameOf(s.shadows)) +
                         ": shadow caches and maps are the march's; paths track every shadow ray (ratio tracking)");
    }
    if (s.quadrature != Quadrature::Riemann) {
        throw InputError(what + " with --quadrature " + std::string(nameOf(s.quadrature)) +
                         ": the quadrature is the march's; paths sample their collisions with no step");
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
