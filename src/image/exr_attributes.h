#pragma once
/// @file exr_attributes.h
/// @brief What an image carries beside its pixels, as EXR header attributes, for the flat and
/// the deep writers and readers: its metadata as string attributes and its camera
/// (ImageCamera) as OpenEXR's standard ones.

#include "zeta/image.h"

#include <OpenEXR/ImfHeader.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

/// The key/value pairs of Image::metadata and DeepImage::metadata.
using ImageMetadata = std::vector<std::pair<std::string, std::string>>;

/// Adds @a metadata as string attributes and, if set, @a camera as worldToCamera and
/// worldToNDC (floats, as the standard has them) and the screen window.
void addImageAttributes(Imf::Header& header, const ImageMetadata& metadata, const std::optional<ImageCamera>& camera);

/// The string attributes of @a header but its part "type" (the file's own, which a writer
/// sets again), in header order, into @a metadata; the camera, if it has both matrices.
void readImageAttributes(const Imf::Header& header, ImageMetadata& metadata, std::optional<ImageCamera>& camera);

} // namespace zeta
