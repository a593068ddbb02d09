#pragma once
/// @file image_compare.h
/// @brief Per-channel comparison of two images, for test assertions.

#include "render/image.h"

#include <string>

namespace zeta::test {

struct ImageDifference {
    double maxAbs = 0.0;  ///< over every channel of every pixel
    double rms = 0.0;
    int worstX = -1, worstY = -1, worstChannel = -1;
    bool sameSize = true;
    std::string describe() const;
};

ImageDifference compareImages(const Image& a, const Image& b);

/// Mean of a channel over the image.
double channelMean(const Image& image, int channel);

/// Read a float RGBA EXR written by zeta (for CLI tests).
Image readExr(const std::string& path);

} // namespace zeta::test
