#include "render/pixel_loop.h"

#include "core/parallel_for.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>

namespace zeta {

namespace {

/// Image tiles are the unit of parallel work and of progress.
constexpr int kTileSize = 16;

} // namespace

RenderStats
forEachPixelRow(const PixelRect& w, const RenderControl& control,
                const std::function<void(int, int, int, RenderStats&)>& rowBody)
{
    tbb::enumerable_thread_specific<RenderStats> stats;
    // The tiles cover the image's window: the whole image, or the crop of a farm tile.
    const int tilesX = (w.width() + kTileSize - 1) / kTileSize, tilesY = (w.height() + kTileSize - 1) / kTileSize;
    const int tiles = tilesX * tilesY;
    std::atomic<int> done{0};
    parallelFor(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& range) {
        RenderStats& s = stats.local();
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            const int x0 = w.x0 + (tile % tilesX) * kTileSize, y0 = w.y0 + (tile / tilesX) * kTileSize;
            // Row by row, so a cancelled render stops within a row's work (a tile of a heavy
            // lit render can take longer than the 100 ms a caller may wait).
            for (int y = y0; y < std::min(y0 + kTileSize, w.y1); ++y) {
                if (control.cancelled()) return;
                rowBody(x0, y, std::min(x0 + kTileSize, w.x1), s);
            }
            control.report(double(++done) / tiles);
        }
    });
    RenderStats total;
    for (const auto& s : stats) total += s;
    return total;
}

} // namespace zeta
