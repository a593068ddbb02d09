#pragma once
/// @file image.h
/// @brief A float RGBA image, row 0 at the top, with the metadata written beside it; it may
/// hold only a rectangle of a larger image (a render-farm tile).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

/// @brief Pixels [x0, x1) x [y0, y1) of an image, in the full image's pixel coordinates
/// (column i, row j, row 0 at the top).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    /// Whether it lies inside a @a w x @a h image.
    bool inside(int w, int h) const { return x0 >= 0 && y0 >= 0 && x1 <= w && y1 <= h; }
    bool operator==(const PixelRect&) const = default;
};

/// @brief The camera that made an image, as OpenEXR's standard attributes hold it, so that a
/// compositor can reproject: matrices for row vectors (p' = p M, Imath's and OpenVDB's
/// convention), stored row-major.
struct ImageCamera {
    /// World to camera space: x to the right and y up in the image, z along the view (OpenEXR's
    /// left-handed camera space), the eye at the origin.
    std::array<double, 16> worldToCamera{};
    /// World to normalized device coordinates: (0, 0) the display window's top-left corner,
    /// (1, 1) its bottom-right, once x and y are divided by w (1 for an orthographic camera).
    std::array<double, 16> worldToNDC{};
    /// OpenEXR's screen window, centred at (0, 0): the image plane's width at distance 1 from
    /// a perspective camera, in world units for an orthographic one.
    double screenWindowWidth = 2.0;
    bool operator==(const ImageCamera&) const = default;
};

struct Image {
    int width = 0, height = 0;  ///< of the pixels held
    /// Where the held pixels sit in the full image (an EXR's data window inside its display
    /// window): a whole image is window {0, 0, width, height} of a width x height display.
    PixelRect window;
    int displayWidth = 0, displayHeight = 0;
    /// Interleaved R, G, B, A per pixel, rows top to bottom. RGB is associated colour
    /// (C + T * I0), A = 1 - T.
    std::vector<float> rgba;
    /// Key/value pairs describing how the image was made (written into the EXR header).
    std::vector<std::pair<std::string, std::string>> metadata;
    /// Single-channel AOV layers (name, width*height values), written as EXR channels.
    std::vector<std::pair<std::string, std::vector<float>>> layers;
    /// The camera, written as the EXR's worldToCamera, worldToNDC and screen window.
    std::optional<ImageCamera> camera;

    Image() = default;
    /// A whole w x h image, zeroed.
    Image(int w, int h) : Image(w, h, PixelRect{0, 0, w, h}) {}
    /// The pixels @a part of a @a w x @a h image, zeroed.
    Image(int w, int h, const PixelRect& part)
        : width(part.width()), height(part.height()), window(part), displayWidth(w), displayHeight(h),
          rgba(std::size_t(part.width()) * std::size_t(part.height()) * 4, 0.0f)
    {
    }

    /// Whether it holds the whole of its display window.
    bool whole() const { return window == PixelRect{0, 0, displayWidth, displayHeight}; }
    /// Index of full-image pixel (i, j), which must lie in the window, into a layer.
    std::size_t indexOf(int i, int j) const { return std::size_t(j - window.y0) * width + std::size_t(i - window.x0); }
    /// RGBA of full-image pixel (i, j), which must lie in the window.
    float* pixel(int i, int j) { return &rgba[indexOf(i, j) * 4]; }
    const float* pixel(int i, int j) const { return &rgba[indexOf(i, j) * 4]; }
};

} // namespace zeta
