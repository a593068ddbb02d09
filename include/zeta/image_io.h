#pragma once
/// @file image_io.h
/// @brief OpenEXR and PNG output, each written atomically, and reading OpenEXR back.

#include "zeta/image.h"
#include "zeta/options.h"

#include <string>

namespace zeta {

/// @brief How an EXR stores its channels.
struct ExrFormat {
    /// Every channel as a 16-bit half (11 significant bits, largest finite 65504: values past
    /// it become inf) instead of a 32-bit float.
    bool half = false;
    ExrCompression compression = ExrCompression::Zip;
    bool operator==(const ExrFormat&) const = default;
};

/// @brief RGBA OpenEXR with the image's layers as further channels and its metadata as
/// string attributes, in @a format (float channels, zip, unless told).
/// @param threads how many threads compress its blocks of scanlines at once (OpenEXR's
/// thread pool); 1 compresses them on the calling thread. The file is the same either way.
/// @throw InputError naming the file if it cannot be written.
void writeExr(const Image& image, const std::string& path, int threads = 1, const ExrFormat& format = {});

/// @brief How the EXR at @a path stores its channels: its compression, and half if its R
/// channel (else its first) is half.
/// @throw InputError naming the file if it cannot be read.
ExrFormat exrFormatOf(const std::string& path);

/// @brief 8-bit sRGB preview (RGB, clamped to [0, 1] before encoding).
/// @throw InputError naming the file if it cannot be written.
void writePng(const Image& image, const std::string& path);

/// @brief Read an RGBA OpenEXR (missing channels read as 0) with its string attributes, and
/// every other full-resolution channel (the AOVs) as a layer of Image::layers, in file order.
/// @throw InputError naming the file if it cannot be read.
Image readExr(const std::string& path);

/// The sRGB transfer function of a linear value, clamped to [0, 1].
double linearToSrgb(double linear);

} // namespace zeta
