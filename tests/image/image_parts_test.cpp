/// @file image_parts_test.cpp
/// @brief Farm tiles: --tile bands cover the image once, a crop renders each of its pixels
/// bit for bit as the whole render does (both models, AOVs and jitter included), parts
/// survive an EXR round trip with their windows, and mergeParts refuses what cannot be whole.

#include "support/test_volumes.h"
#include "zeta/image_io.h"
#include "zeta/image_parts.h"
#include "zeta/render_job.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace zeta::test {
namespace image_parts_test {

TEST(TileOf, BandsCoverEveryRowOnceWithHeightsWithinOne)
{
    for (int height : {1, 7, 48, 1080}) {
        for (int count : {1, 2, 3, 4, 7}) {
            if (count > height) continue;
            int next = 0, smallest = height, largest = 0;
            for (int i = 0; i < count; ++i) {
                const PixelRect r = tileOf(i, count, 33, height);
                EXPECT_EQ(r.y0, next);
                EXPECT_EQ(r.x0, 0);
                EXPECT_EQ(r.x1, 33);
                next = r.y1;
                smallest = std::min(smallest, r.height());
                largest = std::max(largest, r.height());
            }
            EXPECT_EQ(next, height);
            EXPECT_LE(largest - smallest, 1);
        }
    }
}

TEST(TileOf, RefusesTilesThatDoNotExist)
{
    for (auto [i, n] : {std::pair{4, 4}, {-1, 4}, {0, 0}, {0, 49}}) {
        try {
            tileOf(i, n, 64, 48);
            FAIL() << i << "/" << n;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("--tile"), std::string::npos) << e.what();
        }
    }
}

TEST(CheckCrop, RefusesEmptyOrOutsideRectangles)
{
    EXPECT_NO_THROW(checkCrop({0, 0, 64, 48}, 64, 48));
    EXPECT_NO_THROW(checkCrop({63, 47, 64, 48}, 64, 48));
    for (const PixelRect& r : {PixelRect{0, 0, 0, 48}, {10, 10, 5, 20}, {-1, 0, 10, 10}, {0, 0, 65, 48}, {0, 40, 10, 49}}) {
        EXPECT_THROW(checkCrop(r, 64, 48), InputError);
    }
}

/// The parts' pixels and layers equal the whole image's, bit for bit.
void
expectPartsMatch(const Image& whole, const std::vector<Image>& parts, const std::string& what)
{
    for (const Image& part : parts) {
        ASSERT_EQ(part.layers.size(), whole.layers.size()) << what;
        for (int j = part.window.y0; j < part.window.y1; ++j) {
            for (int i = part.window.x0; i < part.window.x1; ++i) {
                for (int c = 0; c < 4; ++c) {
                    ASSERT_EQ(part.pixel(i, j)[c], whole.pixel(i, j)[c]) << what << " pixel " << i << "," << j;
                }
                for (std::size_t l = 0; l < whole.layers.size(); ++l) {
                    ASSERT_EQ(part.layers[l].second[part.indexOf(i, j)], whole.layers[l].second[whole.indexOf(i, j)])
                        << what << " layer " << whole.layers[l].first;
                }
            }
        }
    }
    std::vector<std::string> names;
    for (std::size_t k = 0; k < parts.size(); ++k) names.push_back(what + " part " + std::to_string(k));
    const Image merged = mergeParts(parts, names);
    EXPECT_EQ(merged.rgba, whole.rgba) << what;
    ASSERT_EQ(merged.layers.size(), whole.layers.size());
    for (std::size_t l = 0; l < whole.layers.size(); ++l) EXPECT_EQ(merged.layers[l], whole.layers[l]) << what;
}

/// Crops of a 61x45 image: bands, and a 2x2 grid not aligned to the kernel's 16-pixel tiles.
std::vector<std::vector<PixelRect>>
tilings(int w, int h)
{
    std::vector<std::vector<PixelRect>> all;
    for (int n : {1, 3, 7}) {
        std::vector<PixelRect> bands;
        for (int i = 0; i < n; ++i) bands.push_back(tileOf(i, n, w, h));
        all.push_back(bands);
    }
    all.push_back({{0, 0, 23, 19}, {23, 0, w, 19}, {0, 19, 23, h}, {23, 19, w, h}});
    return all;
}

TEST(Crop, ZetaPartsAreTheWholeRendersPixelsBitForBit)
{
    initOpenVdb();
    auto grid = fogSphere(10.0f, openvdb::Vec3f(0.5f), 0.5f);
    RenderJob job;
    job.scene.settings.width = 61;
    job.scene.settings.height = 45;
    job.scene.settings.jitter = true;  // the hash of the full-image pixel, not of the part's
    job.scene.settings.aovs = {"transmittance", "depth", "samples"};
    job.scene.medium.sigmaS = openvdb::Vec3d(0.5);
    job.scene.lights.push_back(Light{});
    const RenderOutput whole = render(VolumeGrids{grid}, job);
    int k = 0;
    for (const auto& tiling : tilings(61, 45)) {
        std::vector<Image> parts;
        for (const PixelRect& r : tiling) {
            RenderJob part = job;
            part.scene.settings.crop = r;
            parts.push_back(render(VolumeGrids{grid}, part).image);
            EXPECT_EQ(parts.back().window, r);
            EXPECT_EQ(parts.back().displayWidth, 61);
        }
        expectPartsMatch(whole.image, parts, "zeta tiling " + std::to_string(k++));
    }
}

TEST(Crop, VdbRenderModelPartsAreTheWholeRendersPixelsBitForBit)
{
    initOpenVdb();
    auto grid = fogSphere(10.0f, openvdb::Vec3f(0.5f), 0.5f);
    const RenderJob job = vdbRenderJob(61, 45, openvdb::Vec3d(5.0, 3.0, 30.0));
    const RenderOutput whole = render(VolumeGrids{grid}, job);
    int k = 0;
    for (const auto& tiling : tilings(61, 45)) {
        std::vector<Image> parts;
        for (const PixelRect& r : tiling) {
            RenderJob part = job;
            part.vdbRender.crop = r;
            parts.push_back(render(VolumeGrids{grid}, part).image);
        }
        expectPartsMatch(whole.image, parts, "vdb_render tiling " + std::to_string(k++));
    }
}

TEST(Crop, PartsKeepTheirWindowsThroughExr)
{
    initOpenVdb();
    auto grid = fogSphere(6.0f, openvdb::Vec3f(0.0f), 0.5f);
    RenderJob job;
    job.scene.settings.width = 40;
    job.scene.settings.height = 30;
    job.scene.settings.aovs = {"transmittance"};
    // OpenEXR keeps channels sorted by name: compare with the whole render as a file too.
    const std::string dir = scratchFolder();
    writeOutputs(render(VolumeGrids{grid}, job), {Output{dir + "/whole.exr", {"transmittance"}, {}, false}});
    const Image whole = readExr(dir + "/whole.exr");
    EXPECT_TRUE(whole.whole());
    std::vector<Image> parts;
    for (int i = 0; i < 3; ++i) {
        RenderJob part = job;
        part.scene.settings.crop = tileOf(i, 3, 40, 30);
        RenderOutput out = render(VolumeGrids{grid}, part);
        const std::string path = dir + "/part" + std::to_string(i) + ".exr";
        writeOutputs(out, {Output{path, {"transmittance"}, {}, false}});
        parts.push_back(readExr(path));
        EXPECT_EQ(parts.back().window, *part.scene.settings.crop);
        EXPECT_EQ(parts.back().displayWidth, 40);
        EXPECT_EQ(parts.back().displayHeight, 30);
        EXPECT_FALSE(parts.back().whole());
    }
    expectPartsMatch(whole, parts, "exr parts");
}

TEST(MergeParts, RefusesOverlapsHolesAndMismatches)
{
    Image a(8, 6, {0, 0, 8, 3}), b(8, 6, {0, 3, 8, 6});
    EXPECT_NO_THROW(mergeParts({a, b}, {"a", "b"}));
    auto refused = [](const std::vector<Image>& parts, const std::string& key) {
        std::vector<std::string> names;
        for (std::size_t k = 0; k < parts.size(); ++k) names.push_back("p" + std::to_string(k));
        try {
            mergeParts(parts, names);
            ADD_FAILURE() << "merged; expected: " << key;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
        }
    };
    refused({a}, "in no part");
    refused({a, b, Image(8, 6, {2, 2, 4, 4})}, "in another part");
    refused({a, Image(9, 6, {0, 3, 9, 6})}, "9x6");
    Image layered = b;
    layered.layers.emplace_back("depth.Z", std::vector<float>(24, 0.0f));
    refused({a, layered}, "layers");
    refused({}, "no parts");
}

} // namespace image_parts_test
} // namespace zeta::test
