#pragma once
/// @file image.h
/// @brief A float RGBA image, row 0 at the top, with the metadata written beside it.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

struct Image {
    int width = 0, height = 0;
    /// Interleaved R, G, B, A per pixel, rows top to bottom. RGB is associated colour
    /// (C + T * I0), A = 1 - T.
    std::vector<float> rgba;
    /// Key/value pairs describing how the image was made (written into the EXR header).
    std::vector<std::pair<std::string, std::string>> metadata;
    /// Single-channel AOV layers (name, width*height values), written as EXR channels.
    std::vector<std::pair<std::string, std::vector<float>>> layers;

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * h * 4, 0.0f) {}
    float* pixel(int i, int j) { return &rgba[(std::size_t(j) * width + i) * 4]; }
    const float* pixel(int i, int j) const { return &rgba[(std::size_t(j) * width + i) * 4]; }
};

} // namespace zeta
