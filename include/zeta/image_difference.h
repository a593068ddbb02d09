#pragma once
/// @file image_difference.h
/// @brief Per-channel comparison of two images (zeta diff, and the tests).

#include "zeta/image.h"

#include <string>

namespace zeta {

struct ImageDifference {
    bool sameSize = true;  ///< same size, and the same part of the same display size
    double maxAbs = 0.0;  ///< over every channel of every pixel; infinite if a NaN differs
    double rms = 0.0;     ///< over every channel of every pixel
    double maxAbsPerChannel[4] = {0.0, 0.0, 0.0, 0.0};
    int worstX = -1, worstY = -1, worstChannel = -1;
    /// "max |diff| 1e-07 at pixel (3,4) channel 1, rms 2e-09"
    std::string describe() const;
};

ImageDifference compareImages(const Image& a, const Image& b);

/// Mean of one channel (0..3 for R, G, B, A) over the image.
double channelMean(const Image& image, int channel);

} // namespace zeta
