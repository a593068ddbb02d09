#include "render/kernel.h"

#include "core/parallel_for.h"

#include <atomic>
#include <cstring>
#include <string>

namespace zeta {

float*
KernelContext::layer(const char* name) const
{
    for (auto& [layerName, values] : image->layers) {
        if (layerName == name) return values.data();
    }
    return nullptr;
}

namespace detail {

namespace {

/// Image tiles are the unit of parallel work and of progress.
constexpr int kTileSize = 16;

} // namespace

AovLayers::AovLayers(const KernelContext& c)
{
    static const char* const channels[3] = {"R", "G", "B"};
    for (int ch = 0; ch < 3; ++ch) {
        T[ch] = c.layer(("transmittance." + std::string(channels[ch])).c_str());
        emission[ch] = c.layer(("emission." + std::string(channels[ch])).c_str());
        scatter[ch] = c.layer(("scatter." + std::string(channels[ch])).c_str());
    }
    depth = c.layer("depth.Z");
    depthMean = c.layer("depth_mean.Z");
    samples = c.layer("samples.Y");
    if (c.aovPerLight) {
        for (std::size_t l = 0; l < c.lights.size(); ++l) {
            for (int ch = 0; ch < 3; ++ch) {
                perLight.push_back(c.layer(("scatter_light" + std::to_string(l) + "." + channels[ch]).c_str()));
            }
        }
    }
}

RenderStats
integrateTiles(const KernelContext& c, const std::function<void(int, int, int, int, RenderStats&)>& tileBody)
{
    tbb::enumerable_thread_specific<RenderStats> stats;
    // The tiles cover the image's window: the whole image, or the crop of a farm tile.
    const PixelRect& w = c.image->window;
    const int tilesX = (w.width() + kTileSize - 1) / kTileSize, tilesY = (w.height() + kTileSize - 1) / kTileSize;
    const int tiles = tilesX * tilesY;
    std::atomic<int> done{0};
    parallelFor(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& range) {
        RenderStats& s = stats.local();
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            const int x0 = w.x0 + (tile % tilesX) * kTileSize, y0 = w.y0 + (tile / tilesX) * kTileSize;
            // Row by row, so a cancelled render stops within a row's work (a tile of a heavy
            // lit render can take longer than the 100 ms a caller may wait); render() throws.
            for (int y = y0; y < std::min(y0 + kTileSize, w.y1); ++y) {
                if (c.control->cancelled()) return;
                tileBody(x0, y, std::min(x0 + kTileSize, w.x1), y + 1, s);
            }
            const int n = ++done;
            c.control->report(double(n) / tiles);
        }
    });
    RenderStats total;
    for (const auto& s : stats) total += s;
    return total;
}

} // namespace detail

} // namespace zeta
