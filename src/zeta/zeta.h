#pragma once
/// @file zeta.h
/// @brief zeta's library API, one include: build a RenderJob (a scene from .vdb files or
/// grids in memory, every option of `zeta render`), render() it with a progress callback and
/// a CancelToken, read the image and its AOVs as float arrays, writeOutputs(); render frame
/// sequences and farm tiles, and merge the tiles.
///
/// Errors are exceptions: InputError (bad input, with a message naming the file, grid or
/// option) and RenderCancelled. Nothing here calls exit or writes to stdout or stderr.

#include "render/image_io.h"
#include "render/image_parts.h"
#include "render/render_budget.h"
#include "zeta/frame_sequence.h"
#include "zeta/render_job.h"
#include "zeta/version.h"
