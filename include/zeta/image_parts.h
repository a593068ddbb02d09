#pragma once
/// @file image_parts.h
/// @brief Parts of an image for render farms: crops, the tiles of `--tile I/N`, and merging
/// rendered parts back into the whole image.

#include "zeta/deep_image.h"
#include "zeta/image.h"

#include <string>
#include <vector>

namespace zeta {

/// @throw InputError (naming --crop) unless @a crop is a non-empty rectangle inside a
/// @a width x @a height image.
void checkCrop(const PixelRect& crop, int width, int height);

/// @brief Tile @a index (0-based) of @a count: the image cut into @a count bands of whole
/// rows, their heights differing by at most one, top to bottom.
/// @throw InputError (naming --tile) unless 0 <= index < count <= height.
PixelRect tileOf(int index, int count, int width, int height);

/// @brief The whole image from parts of it (their windows inside one display window).
/// @details Every part must have the same display size and the same layers in the same
/// order; together they must cover every pixel exactly once. Pixels and layers are copied
/// bit for bit; the metadata is the first part's. @a names label the parts in errors.
/// @throw InputError naming the part (or the uncovered pixel) that breaks a rule.
Image mergeParts(const std::vector<Image>& parts, const std::vector<std::string>& names);

/// @brief The whole deep image from deep parts of it, by mergeParts' rules (samples and
/// layer values copied pixel for pixel). @throw InputError as mergeParts.
DeepImage mergeDeepParts(const std::vector<DeepImage>& parts, const std::vector<std::string>& names);

} // namespace zeta
