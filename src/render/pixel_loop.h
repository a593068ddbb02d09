#pragma once
/// @file pixel_loop.h
/// @brief The one loop over a render's pixels, for either model: image tiles in parallel,
/// row by row, stopping at a cancel and reporting progress per tile.

#include "zeta/control.h"
#include "zeta/image.h"
#include "zeta/stats.h"

#include <functional>

namespace zeta {

/// @brief Every pixel of @a window through @a rowBody(x0, y, x1, stats), one row of one tile
/// at a time, in parallel over 16 x 16 tiles; the stats of all calls summed.
/// @details A raised token skips the remaining rows (the caller throws: the image is
/// incomplete); progress is the fraction of tiles done.
RenderStats forEachPixelRow(const PixelRect& window, const RenderControl& control,
                            const std::function<void(int x0, int y, int x1, RenderStats&)>& rowBody);

} // namespace zeta
