#pragma once
/// @file emission_absorption.h
/// @brief The grey emission-absorption model most render tests are written in: settings
/// that carry the extinction and constant source, and the render entry points taking them.
///
/// These overloads are found by argument-dependent lookup on EaSettings, so a test calls
/// render(volume, settings) as a user of VolumeScene::emissionAbsorption would.

#include "accuracy/accuracy_study.h"
#include "accuracy/error_estimate.h"
#include "accuracy/reference.h"
#include "render/renderer.h"

namespace zeta::test {

/// RenderSettings plus the model: sigma_t per unit density per world unit, source L.
struct EaSettings : RenderSettings {
    double extinction = 1.0;
    openvdb::Vec3d emission{1.0};
};

inline VolumeScene
sceneOf(const DensityVolume& volume, const EaSettings& s)
{
    return VolumeScene::emissionAbsorption(volume, s.extinction, s.emission);
}

inline RenderResult
render(const DensityVolume& volume, const EaSettings& s, const ProgressCallback& progress = {})
{
    return zeta::render(sceneOf(volume, s), s, progress);
}

inline ReferenceResult
renderReference(const DensityVolume& volume, const EaSettings& s, const ProgressCallback& progress = {})
{
    return zeta::renderReference(sceneOf(volume, s), s, progress);
}

inline EstimatedRender
renderWithErrorEstimate(const DensityVolume& volume, const EaSettings& s, const ProgressCallback& progress = {})
{
    return zeta::renderWithErrorEstimate(sceneOf(volume, s), s, progress);
}

inline EstimatedRender
renderToTolerance(const DensityVolume& volume, const EaSettings& s, double tolerance,
                  const ProgressCallback& progress = {})
{
    return zeta::renderToTolerance(sceneOf(volume, s), s, tolerance, progress);
}

inline StudyResult
runStudy(const DensityVolume& volume, const EaSettings& s, const StudyPlan& plan, const ProgressCallback& progress = {})
{
    return zeta::runStudy(sceneOf(volume, s), s, plan, progress);
}

} // namespace zeta::test
