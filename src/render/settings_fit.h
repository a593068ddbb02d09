#pragma once
/// @file settings_fit.h
/// @brief What a render's settings ask of its scene, refused by name where the kernels cannot
/// give it: the study's rules, deep images, motion blur.

#include "render/volume_scene.h"
#include "zeta/settings.h"

namespace zeta {

/// Whether @a s asks for the AOV layer @a aov.
bool asksFor(const RenderSettings& s, const char* aov);

/// @brief The quadrature rules other than riemann integrate the grey constant-source model
/// only, into RGBA. @throw InputError naming --quadrature otherwise.
void checkRuleFits(const RenderSettings& s, const EffectSet& e);

/// @brief A deep sample holds one opacity. @throw InputError for a deep image of RGB extinction.
void checkDeepFits(const RenderSettings& s, const EffectSet& e, const VolumeScene& scene);

/// @brief What path tracing cannot do (a transfer function, RGB extinction, motion blur, a deep
/// image, the depth AOV, shadow caches and maps, rules other than riemann), and the march's
/// lack of a variance. @throw InputError naming the pair.
void checkIntegratorFits(const RenderSettings& s, const EffectSet& e, const VolumeScene& scene);

/// @brief What a motion-blurred render cannot do (shadow caches and maps, a deep image, the
/// depth AOV). @throw InputError naming the pair.
void checkMotionFits(const RenderSettings& s);

/// @brief How far, in voxels, a moving medium's samples read from where they are: its largest
/// speed times the shutter's longest time, over the shortest voxel edge. 0 for a static one
/// (no motion blur asked, no velocity, or a zero shutter).
double motionReach(const VolumeScene& scene, const RenderSettings& s);

} // namespace zeta
