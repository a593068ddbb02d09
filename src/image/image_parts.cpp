#include "zeta/image_parts.h"

#include "core/format.h"
#include "zeta/error.h"

#include <algorithm>
#include <cstdint>

namespace zeta {

void
checkCrop(const PixelRect& crop, int width, int height)
{
    if (crop.empty() || !crop.inside(width, height)) {
        throw InputError("--crop " + str(crop.x0) + "," + str(crop.y0) + "," + str(crop.x1) + "," + str(crop.y1) +
                         ": must be X0,Y0,X1,Y1 with 0 <= X0 < X1 <= " + str(width) + " and 0 <= Y0 < Y1 <= " +
                         str(height) + " (pixels, X1 and Y1 exclusive)");
    }
}

PixelRect
tileOf(int index, int count, int width, int height)
{
    if (count < 1 || count > height || index < 0 || index >= count) {
        throw InputError("--tile " + str(index) + "/" + str(count) + ": must be I/N with 0 <= I < N <= " +
                         str(height) + " (the image's rows)");
    }
    // Row bands: band k starts at floor(k * height / count).
    auto rowOf = [&](int k) { return int(std::int64_t(k) * height / count); };
    return PixelRect{0, rowOf(index), width, rowOf(index + 1)};
}

namespace {

/// @brief Stitches parts into @a whole (sized as their display window): every rule of
/// mergeParts checked, then @a copy(part, i, j, p) per pixel of each part's window, p the
/// whole's index of (i, j). @a layersOf names a part's layers.
template <typename ImageT, typename LayersF, typename CopyF>
void
stitch(ImageT& whole, const std::vector<ImageT>& parts, const std::vector<std::string>& names, LayersF&& layersOf,
       CopyF&& copy)
{
    const int width = whole.displayWidth, height = whole.displayHeight;
    std::vector<std::uint8_t> covered(std::size_t(width) * std::size_t(height), 0);
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const ImageT& part = parts[k];
        const std::string& name = names.at(k);
        if (part.displayWidth != width || part.displayHeight != height) {
            throw InputError(name + ": a part of a " + str(part.displayWidth) + "x" + str(part.displayHeight) +
                             " image, not of " + str(width) + "x" + str(height) + " like " + names[0]);
        }
        if (part.window.empty() || !part.window.inside(width, height)) {
            throw InputError(name + ": its pixels lie outside its image");
        }
        if (layersOf(part) != layersOf(parts.front())) throw InputError(name + ": its layers differ from those of " + names[0]);
        const PixelRect& w = part.window;
        for (int j = w.y0; j < w.y1; ++j) {
            for (int i = w.x0; i < w.x1; ++i) {
                const std::size_t p = std::size_t(j) * std::size_t(width) + std::size_t(i);
                if (covered[p]) {
                    throw InputError(name + ": pixel (" + str(i) + ", " + str(j) + ") is in another part too");
                }
                covered[p] = 1;
                copy(part, i, j, p);
            }
        }
    }
    const auto hole = std::find(covered.begin(), covered.end(), 0);
    if (hole != covered.end()) {
        const std::size_t p = std::size_t(hole - covered.begin());
        throw InputError("zeta merge: pixel (" + str(p % width) + ", " + str(p / width) +
                         ") is in no part: the parts do not cover the image");
    }
}

} // namespace

Image
mergeParts(const std::vector<Image>& parts, const std::vector<std::string>& names)
{
    if (parts.empty()) throw InputError("zeta merge: no parts given");
    const Image& first = parts.front();
    Image whole(first.displayWidth, first.displayHeight);
    whole.metadata = first.metadata;
    whole.camera = first.camera;
    for (const auto& layer : first.layers) {
        whole.layers.emplace_back(layer.first, std::vector<float>(whole.rgba.size() / 4, 0.0f));
    }
    auto layersOf = [](const Image& image) {
        std::vector<std::string> names;
        for (const auto& layer : image.layers) names.push_back(layer.first);
        return names;
    };
    stitch(whole, parts, names, layersOf, [&](const Image& part, int i, int j, std::size_t p) {
        std::copy_n(part.pixel(i, j), 4, whole.pixel(i, j));
        for (std::size_t l = 0; l < part.layers.size(); ++l) {
            whole.layers[l].second[p] = part.layers[l].second[part.indexOf(i, j)];
        }
    });
    return whole;
}

DeepImage
mergeDeepParts(const std::vector<DeepImage>& parts, const std::vector<std::string>& names)
{
    if (parts.empty()) throw InputError("zeta merge: no parts given");
    const DeepImage& first = parts.front();
    DeepImage whole(first.displayWidth, first.displayHeight, PixelRect{0, 0, first.displayWidth, first.displayHeight});
    whole.metadata = first.metadata;
    whole.camera = first.camera;
    whole.layers = first.layers;
    stitch(whole, parts, names, [](const DeepImage& image) { return image.layers; },
           [&](const DeepImage& part, int i, int j, std::size_t) {
               whole.at(i, j) = part.at(i, j);
               whole.layersAt(i, j) = part.layersAt(i, j);
           });
    return whole;
}

} // namespace zeta
