#pragma once
/// @file zeta.h
/// @brief zeta's library API, one include: build a RenderJob (a scene from .vdb files or
/// grids in memory, every option of `zeta render`), render() it with a progress callback and
/// a CancelToken, read the image and its AOVs as float arrays, writeOutputs(); render frame
/// sequences and farm tiles, and merge the tiles.
///
/// Errors are exceptions: InputError (bad input, with a message naming the file, grid or
/// option) and RenderCancelled. Nothing here calls exit or writes to stdout or stderr.

#include "zeta/accuracy_study.h"
#include "zeta/camera.h"
#include "zeta/control.h"
#include "zeta/deep_image.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/fractal_cloud.h"
#include "zeta/frame_sequence.h"
#include "zeta/image.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"
#include "zeta/options.h"
#include "zeta/render_job.h"
#include "zeta/scene.h"
#include "zeta/scene_file.h"
#include "zeta/settings.h"
#include "zeta/stats.h"
#include "zeta/transfer_function.h"
#include "zeta/vdb_file.h"
#include "zeta/vdb_render.h"
#include "zeta/version.h"
