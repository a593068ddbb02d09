#pragma once
/// @file loaded_render.h
/// @brief render(job) in two steps, so that a sequence can read the next frame's volume while
/// this one renders: load the job's volume (any thread), then render it.

#include "render/volume_scene.h"
#include "zeta/render_job.h"

namespace zeta {

/// @brief The grids @a job's scene binds (zeta's model), checked: what render(job) reads first.
/// @throw InputError as render(job) would, naming the file (and the scene file's JSON path).
VolumeScene loadJobVolume(const RenderJob& job);

/// @brief render(job) on @a volume, which loadJobVolume(job) loaded; timed like render(job),
/// from this call (the load is not in RenderOutput::seconds: the caller times it).
RenderOutput renderLoaded(const VolumeScene& volume, const RenderJob& job, const RenderControl& control);

} // namespace zeta
