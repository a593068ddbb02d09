/// @file image_io_test.cpp
/// @brief writeExr on threads: the same file, byte for byte, whatever the thread count, and
/// the pixels read back as written; each compression and half channels (--exr-*).

#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <fstream>
#include <iterator>
#include <string>

namespace zeta::test {
namespace image_io_test {

std::string
bytesOf(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(WriteExr, ThreadsWriteTheSameFileByteForByte)
{
    // Tall enough for many blocks of scanlines (ZIP packs 16 rows a block).
    Image image(97, 301);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = float(i % 977) / 977.0f;
    image.layers.emplace_back("depth", std::vector<float>(std::size_t(97) * 301, 2.5f));
    const std::string dir = scratchFolder();
    writeExr(image, dir + "/one.exr", 1);
    for (const int threads : {2, 3, 8}) {
        const std::string path = dir + "/threads" + std::to_string(threads) + ".exr";
        writeExr(image, path, threads);
        EXPECT_EQ(bytesOf(path), bytesOf(dir + "/one.exr")) << threads << " threads";
    }
    const Image back = readExr(dir + "/threads8.exr");
    EXPECT_EQ(back.rgba, image.rgba);
    ASSERT_EQ(back.layers.size(), 1u);
    EXPECT_EQ(back.layers[0].second, image.layers[0].second);
}

/// A small image with a gradient, a bright value past half's range and an AOV layer.
Image
gradient()
{
    Image image(61, 45);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = float(i % 613) / 97.0f;
    image.rgba[4] = 1e6f;  // pixel 1's R: past 65504
    image.layers.emplace_back("depth.Z", std::vector<float>(std::size_t(61) * 45, 12.375f));
    return image;
}

TEST(WriteExr, EveryCompressionReadsBackItsFormatAndLosslessOnesTheValues)
{
    const Image image = gradient();
    const std::string dir = scratchFolder();
    for (const auto& c : Choices<ExrCompression>::entries) {
        for (const bool half : {false, true}) {
            const ExrFormat format{half, c.value};
            const std::string what = std::string(c.name) + (half ? ", half" : ", float");
            const std::string path = dir + "/" + std::string(c.name) + (half ? "_half" : "") + ".exr";
            writeExr(image, path, 1, format);
            EXPECT_TRUE(exrFormatOf(path) == format) << what;
            const Image back = readExr(path);
            ASSERT_EQ(back.rgba.size(), image.rgba.size()) << what;
            ASSERT_EQ(back.layers.size(), 1u) << what;
            const bool lossy = c.value == ExrCompression::Dwaa || c.value == ExrCompression::Dwab;
            double worst = 0.0;
            for (std::size_t i = 0; i < image.rgba.size(); ++i) {
                const float want = half ? float(Imath::half(image.rgba[i])) : image.rgba[i];
                // Past half's range: inf in half channels; DWA codes RGB through halves and
                // clips it (float channels too), which README states.
                if (i == 4) {
                    if (!lossy) EXPECT_EQ(back.rgba[i], half ? INFINITY : 1e6f) << what << ": a value past half's range";
                    continue;
                }
                if (!lossy) {
                    ASSERT_EQ(back.rgba[i], want) << what << " at " << i;
                } else {
                    worst = std::max(worst, std::abs(double(back.rgba[i]) - want) / std::max(1.0, double(want)));
                }
            }
            // DWA quantizes RGB in a colour space the eye sees: a few percent at worst here.
            if (lossy) EXPECT_LT(worst, 0.05) << what;
            EXPECT_EQ(back.layers[0].second, image.layers[0].second) << what << ": the layer";
        }
    }
}

TEST(WriteExr, HalfChannelsTakeHalfTheBytesOfFloatsUncompressed)
{
    const Image image = gradient();
    const std::string dir = scratchFolder();
    writeExr(image, dir + "/float.exr", 1, ExrFormat{false, ExrCompression::None});
    writeExr(image, dir + "/half.exr", 1, ExrFormat{true, ExrCompression::None});
    const double ratio = double(bytesOf(dir + "/half.exr").size()) / double(bytesOf(dir + "/float.exr").size());
    EXPECT_GT(ratio, 0.45);
    EXPECT_LT(ratio, 0.6);
}

} // namespace image_io_test
} // namespace zeta::test
