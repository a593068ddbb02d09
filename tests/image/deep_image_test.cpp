/// @file deep_image_test.cpp
/// @brief Deep EXRs: written and read back sample for sample (a crop's window, empty pixels,
/// metadata and camera), OpenEXR's flattening and holdout rules.

#include "support/test_volumes.h"
#include "zeta/deep_image.h"
#include "zeta/error.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

namespace zeta::test {
namespace deep_image_test {

/// A 5x4 crop at (2, 1) of a 9x7 image: pixel k holds k % 4 samples (so some none).
DeepImage
cropped()
{
    DeepImage image(9, 7, PixelRect{2, 1, 7, 5});
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        float z = 1.0f + 0.25f * float(p);
        for (std::size_t k = 0; k < p % 4; ++k) {
            const float a = 0.1f * float(k + 1);
            image.pixels[p].push_back(DeepSample{0.3f * a, 0.2f * a, 0.1f * a, a, z, z + 0.5f});
            z += 0.75f;
        }
    }
    image.metadata = {{"zeta:grid", "test"}};
    image.camera = ImageCamera{};
    image.camera->worldToCamera[0] = image.camera->worldToCamera[15] = 1.0;
    return image;
}

TEST(DeepExr, ReadsBackEverySampleOfACropWithItsMetadataAndCamera)
{
    const DeepImage image = cropped();
    const std::string dir = scratchFolder();
    for (const ExrCompression c : {ExrCompression::Zips, ExrCompression::None}) {
        const std::string path = dir + "/deep_" + std::string(nameOf(c)) + ".exr";
        writeDeepExr(image, path, c);
        EXPECT_TRUE(isDeepExr(path));
        const DeepImage back = readDeepExr(path);
        EXPECT_EQ(back.window, image.window) << nameOf(c);
        EXPECT_EQ(back.displayWidth, 9);
        EXPECT_EQ(back.displayHeight, 7);
        EXPECT_EQ(back.pixels, image.pixels) << nameOf(c);
        ASSERT_EQ(back.metadata.size(), 1u);
        EXPECT_EQ(back.metadata[0].second, "test");
        EXPECT_TRUE(back.camera == image.camera);
    }
}

TEST(DeepExr, LayersReadBackValueForValueAndFlattenAsTheColourDoes)
{
    DeepImage image = cropped();
    image.layers = {"emission.B", "emission.G", "emission.R"};
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        for (std::size_t k = 0; k < image.pixels[p].size() * 3; ++k) image.layerValues[p].push_back(0.01f * float(p + k));
    }
    const std::string path = scratchFolder() + "/layers.exr";
    writeDeepExr(image, path);
    const DeepImage back = readDeepExr(path);
    EXPECT_EQ(back.layers, image.layers);
    EXPECT_EQ(back.layerValues, image.layerValues);
    // A layer equal to the colour's R flattens to the flattened R, held out or not.
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        for (std::size_t k = 0; k < image.pixels[p].size(); ++k) image.layerValues[p][3 * k] = image.pixels[p][k].R;
    }
    for (const std::optional<double> holdout : {std::optional<double>(), std::optional<double>(2.3)}) {
        const Image flat = flattenDeepImage(image, holdout);
        EXPECT_EQ(flat.window, image.window);
        ASSERT_EQ(flat.layers.size(), 3u);
        for (std::size_t p = 0; p < image.pixels.size(); ++p) {
            EXPECT_FLOAT_EQ(flat.layers[0].second[p], flat.rgba[4 * p]) << p;
        }
    }
    image.layerValues[3].pop_back();
    EXPECT_THROW(writeDeepExr(image, path), InputError);
}

TEST(DeepExr, AFlatFileIsNotDeepAndLossyCodecsAreRefused)
{
    const std::string dir = scratchFolder();
    writeExr(Image(4, 3), dir + "/flat.exr");
    EXPECT_FALSE(isDeepExr(dir + "/flat.exr"));
    EXPECT_FALSE(isDeepExr(dir + "/missing.exr"));
    EXPECT_THROW(readDeepExr(dir + "/flat.exr"), InputError);
    try {
        writeDeepExr(cropped(), dir + "/piz.exr", ExrCompression::Piz);
        ADD_FAILURE() << "piz accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("a deep EXR takes --exr-compression none or zips (OpenEXR codes deep data with no other), not piz"),
                  std::string::npos)
            << e.what();
    }
}

TEST(DeepExr, FlatteningCompositesFrontToBack)
{
    const std::vector<DeepSample> samples{{0.2f, 0.1f, 0.0f, 0.5f, 1.0f, 2.0f}, {0.4f, 0.4f, 0.4f, 0.5f, 2.0f, 3.0f}};
    const std::array<double, 4> flat = flattenDeep(samples);
    EXPECT_NEAR(flat[0], 0.2 + 0.5 * 0.4, 1e-7);
    EXPECT_NEAR(flat[1], 0.1 + 0.5 * 0.4, 1e-7);
    EXPECT_NEAR(flat[3], 0.75, 1e-7);
    EXPECT_EQ(flattenDeep({})[3], 0.0);
}

TEST(DeepExr, HoldoutCutsTheStraddlingSampleByTheVolumetricRule)
{
    const std::vector<DeepSample> samples{{0.2f, 0.1f, 0.0f, 0.5f, 1.0f, 2.0f}, {0.4f, 0.4f, 0.4f, 0.75f, 2.0f, 4.0f}};
    EXPECT_TRUE(holdOutBehind(samples, 0.5).empty());
    EXPECT_EQ(holdOutBehind(samples, 4.0), samples);
    EXPECT_EQ(holdOutBehind(samples, 2.0), std::vector<DeepSample>{samples[0]});
    // Half of the second sample: alpha 1 - 0.25^(1/2) = 0.5, colour scaled as alpha.
    const std::vector<DeepSample> half = holdOutBehind(samples, 3.0);
    ASSERT_EQ(half.size(), 2u);
    EXPECT_NEAR(half[1].A, 0.5, 1e-6);
    EXPECT_NEAR(half[1].R, 0.4 * 0.5 / 0.75, 1e-6);
    EXPECT_EQ(half[1].ZBack, 3.0f);
    // A sample of emission alone (no alpha) scales with its length.
    const std::vector<DeepSample> glow = holdOutBehind({{1.0f, 1.0f, 1.0f, 0.0f, 0.0f, 4.0f}}, 1.0);
    ASSERT_EQ(glow.size(), 1u);
    EXPECT_NEAR(glow[0].R, 0.25, 1e-7);
}

} // namespace deep_image_test
} // namespace zeta::test
