/// @file image_io_test.cpp
/// @brief writeExr on threads: the same file, byte for byte, whatever the thread count, and
/// the pixels read back as written.

#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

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

} // namespace image_io_test
} // namespace zeta::test
