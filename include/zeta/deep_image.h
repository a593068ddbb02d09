#pragma once
/// @file deep_image.h
/// @brief A deep image: per pixel, volumetric samples front to back, as OpenEXR's deep
/// scanline files hold them ("Interpreting Deep Pixels"), and writing and reading them.

#include "zeta/image.h"
#include "zeta/options.h"

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

/// @brief One volumetric sample of a deep pixel: colour associated (premultiplied) with its
/// own alpha, and the distances along the view axis (world units, from the eye) where it
/// starts and ends, Z < ZBack. Within it the medium is taken as homogeneous: the part of it
/// in front of a depth z in [Z, ZBack] has alpha 1 - (1 - A)^f, f = (z - Z) / (ZBack - Z).
struct DeepSample {
    float R = 0.0f, G = 0.0f, B = 0.0f, A = 0.0f, Z = 0.0f, ZBack = 0.0f;
    bool operator==(const DeepSample&) const = default;
};

/// @brief Per pixel of a window of a display window (as Image), its samples sorted front to
/// back and non-overlapping; a pixel the volume leaves empty has none.
/// @details Layers are further float channels of every sample ("emission.R", ...), associated
/// as the colour is: a layer's flattened value is its share of the flattened colour.
struct DeepImage {
    int width = 0, height = 0;  ///< of the pixels held
    PixelRect window;
    int displayWidth = 0, displayHeight = 0;
    std::vector<std::vector<DeepSample>> pixels;  ///< rows top to bottom
    std::vector<std::string> layers;              ///< the further channels' names
    /// Per pixel, layers.size() values per sample, sample after sample.
    std::vector<std::vector<float>> layerValues;
    std::vector<std::pair<std::string, std::string>> metadata;
    std::optional<ImageCamera> camera;

    DeepImage() = default;
    /// The pixels @a part of a @a w x @a h image, each without samples.
    DeepImage(int w, int h, const PixelRect& part)
        : width(part.width()), height(part.height()), window(part), displayWidth(w), displayHeight(h),
          pixels(std::size_t(part.width()) * std::size_t(part.height())), layerValues(pixels.size())
    {
    }
    /// Full-image pixel (i, j), which must lie in the window.
    std::vector<DeepSample>& at(int i, int j) { return pixels[std::size_t(j - window.y0) * width + (i - window.x0)]; }
    const std::vector<DeepSample>& at(int i, int j) const
    {
        return pixels[std::size_t(j - window.y0) * width + (i - window.x0)];
    }
    /// Full-image pixel (i, j)'s layer values.
    std::vector<float>& layersAt(int i, int j) { return layerValues[std::size_t(j - window.y0) * width + (i - window.x0)]; }
    const std::vector<float>& layersAt(int i, int j) const
    {
        return layerValues[std::size_t(j - window.y0) * width + (i - window.x0)];
    }
};

/// @brief A pixel's samples composited front to back by OpenEXR's rule (C += (1 - A) C_i,
/// A += (1 - A) A_i), in double: RGBA.
std::array<double, 4> flattenDeep(const std::vector<DeepSample>& samples);

/// @brief A pixel's @a layers layer values (@a values, sample after sample) composited as
/// flattenDeep composites its colour.
std::vector<double> flattenDeepLayers(const std::vector<DeepSample>& samples, const std::vector<float>& values,
                                      std::size_t layers);

/// @brief The part of @a samples in front of depth @a z: samples behind it dropped, the one
/// that straddles it cut by OpenEXR's rule (alpha 1 - (1 - A)^f, colour scaled as alpha).
std::vector<DeepSample> holdOutBehind(const std::vector<DeepSample>& samples, double z);

/// @brief What a deep image holds: its samples and their depths.
struct DeepSummary {
    std::size_t pixels = 0, pixelsWithSamples = 0, samples = 0, mostSamples = 0;  ///< most in one pixel
    double zMin = 0.0, zMax = 0.0;  ///< nearest Z and farthest ZBack (0 without samples)
};
DeepSummary summarizeDeep(const DeepImage& deep);

/// @brief The flat image @a deep composites to (RGBA and layers, OpenEXR's rule), with every
/// pixel's samples behind depth @a holdout (along the view axis, world units) held out
/// first if given: what a compositor shows of the deep image behind a card at that depth.
/// The metadata and camera are kept.
Image flattenDeepImage(const DeepImage& deep, std::optional<double> holdout = std::nullopt);

/// @brief A deep scanline OpenEXR with channels R G B A Z ZBack and the layers (float), the
/// metadata as string attributes and the camera as standard ones.
/// @param compression none or zips: the codecs of ours that OpenEXR takes for deep data (others are refused)
/// @param threads how many threads compress its scanlines at once (as writeExr); the file is the same either way
/// @throw InputError naming the file if it cannot be written.
void writeDeepExr(const DeepImage& image, const std::string& path, ExrCompression compression = ExrCompression::Zips,
                  int threads = 1);

/// @brief Read a deep scanline OpenEXR's R G B A Z ZBack (missing channels read as 0), and
/// every other channel as a layer, in file order.
/// @throw InputError naming the file if it cannot be read.
DeepImage readDeepExr(const std::string& path);

/// Whether the EXR at @a path is a deep image (false for a flat one or an unreadable file).
bool isDeepExr(const std::string& path);

} // namespace zeta
