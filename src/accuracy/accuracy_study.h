#pragma once
/// @file accuracy_study.h
/// @brief The study of zeta/accuracy_study.h on a volume already loaded (the tests' in-memory
/// volumes and the public runStudy() alike).

#include "render/volume_scene.h"
#include "zeta/accuracy_study.h"

namespace zeta {

/// @brief runStudy() of zeta/accuracy_study.h on @a volume with @a settings.
StudyResult runStudy(const VolumeScene& volume, const RenderSettings& settings, const StudyPlan& plan,
                     const ProgressCallback& progress = {});

} // namespace zeta
