/// @file frame_sequence_test.cpp
/// @brief Frame sequences: the three pattern styles, frame ranges, and a sequence that
/// renders, holds one camera, resumes with skipExisting to the same bits, and names a
/// missing frame unless told to skip it.

#include "support/test_volumes.h"
#include "zeta/frame_sequence.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

namespace zeta::test {
namespace frame_sequence_test {

namespace fs = std::filesystem;

std::vector<char>
readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string
metadataValue(const Image& image, const std::string& key)
{
    for (const auto& [k, v] : image.metadata) {
        if (k == key) return v;
    }
    return "";
}

TEST(FramePattern, HashesPrintfAndHoudiniPadTheFrame)
{
    EXPECT_EQ(framePath("smoke.####.vdb", 12), "smoke.0012.vdb");
    EXPECT_EQ(framePath("smoke.%04d.vdb", 12), "smoke.0012.vdb");
    EXPECT_EQ(framePath("smoke.$F4.vdb", 12), "smoke.0012.vdb");
    EXPECT_EQ(framePath("smoke.$F.vdb", 12), "smoke.12.vdb");
    EXPECT_EQ(framePath("smoke.%d.vdb", 12), "smoke.12.vdb");
    EXPECT_EQ(framePath("s.#.vdb", 12345), "s.12345.vdb");  // padding is a minimum
    EXPECT_EQ(framePath("s.####.vdb", -3), "s.-003.vdb");
    EXPECT_EQ(framePath("shot_$F3/img.####.exr", 7), "shot_007/img.0007.exr");
    EXPECT_EQ(framePath("plain.vdb", 7), "plain.vdb");
    EXPECT_TRUE(hasFramePattern("a.####.vdb"));
    EXPECT_TRUE(hasFramePattern("a.%04d.vdb"));
    EXPECT_TRUE(hasFramePattern("a.$F4.vdb"));
    EXPECT_FALSE(hasFramePattern("a.vdb"));
    EXPECT_FALSE(hasFramePattern("100%.vdb"));
    EXPECT_THROW(framePath("s.%012d.vdb", 1), InputError);
}

TEST(FrameRange, ParsesRangesStepsAndSingleFrames)
{
    EXPECT_EQ(FrameRange::parse("1-240").frames().size(), 240u);
    EXPECT_EQ(FrameRange::parse("1-10:3").frames(), (std::vector<int>{1, 4, 7, 10}));
    EXPECT_EQ(FrameRange::parse("1-9:3").frames(), (std::vector<int>{1, 4, 7}));
    EXPECT_EQ(FrameRange::parse("5").frames(), (std::vector<int>{5}));
    EXPECT_EQ(FrameRange::parse("-2-1").frames(), (std::vector<int>{-2, -1, 0, 1}));
    for (const char* bad : {"", "10-1", "1-5:0", "1-5:-1", "a", "1-", "-", "1-5:", "1.5-3", "5:2", "1-2-3"}) {
        try {
            FrameRange::parse(bad);
            ADD_FAILURE() << "parsed '" << bad << "'";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("--frames"), std::string::npos) << e.what();
        }
    }
}

/// Frames 1..n of a sphere drifting along x, written as dir/fog.####.vdb.
void
writeFrames(const std::string& dir, int n)
{
    initOpenVdb();
    for (int f = 1; f <= n; ++f) {
        auto grid = fogSphere(5.0f + 0.3f * float(f), openvdb::Vec3f(0.8f * float(f), 0.0f, 0.0f), 0.5f);
        writeVdb(framePath(dir + "/fog.####.vdb", f), {grid});
    }
}

RenderJob
sequenceJob(const std::string& dir)
{
    RenderJob job;
    job.scene.settings.width = 32;
    job.scene.settings.height = 24;
    job.scene.volume.file = dir + "/fog.####.vdb";
    job.scene.outputs = {Output{dir + "/out/fog.$F4.exr", {"transmittance"}, {}, false}};
    fs::create_directories(dir + "/out");
    return job;
}

std::vector<FrameReport::Status>
run(const RenderJob& job, const SequenceOptions& o, std::vector<std::string>* cameras = nullptr)
{
    std::vector<FrameReport::Status> seen;
    renderSequence(job, o, [&](const FrameReport& f) {
        seen.push_back(f.status);
        if (cameras && f.output) cameras->push_back(f.output->camera->describe());
    });
    return seen;
}

TEST(Sequence, FramesReadAheadRenderAsEachFrameAlone)
{
    // Frames 2..5 are read while the one before renders; every image must be the one that
    // frame gives rendered on its own with the sequence's camera.
    const std::string dir = scratchFolder();
    writeFrames(dir, 5);
    const RenderJob job = sequenceJob(dir);
    std::vector<std::vector<float>> images;
    std::optional<Camera> camera;
    renderSequence(job, SequenceOptions{FrameRange::parse("1-5")}, [&](const FrameReport& f) {
        ASSERT_TRUE(f.output);
        images.push_back(f.output->image.rgba);
        camera = f.output->camera;
    });
    ASSERT_EQ(images.size(), 5u);
    ASSERT_TRUE(camera);
    for (int f = 1; f <= 5; ++f) {
        RenderJob alone = job;
        alone.scene.volume.file = framePath(job.scene.volume.file, f);
        alone.scene.settings.camera.eye = camera->eye();
        alone.scene.settings.camera.lookat = camera->lookat();
        EXPECT_EQ(render(alone).image.rgba, images[std::size_t(f - 1)]) << "frame " << f;
    }
}

TEST(Sequence, RendersEveryFrameWithOneCameraAndResumesToTheSameBits)
{
    const std::string dir = scratchFolder();
    writeFrames(dir, 5);
    const RenderJob job = sequenceJob(dir);
    SequenceOptions o;
    o.range = FrameRange::parse("1-5");
    std::vector<std::string> cameras;
    using S = FrameReport::Status;
    EXPECT_EQ(run(job, o, &cameras), std::vector<S>(5, S::Rendered));
    for (const std::string& c : cameras) EXPECT_EQ(c, cameras.front()) << "the camera moved between frames";
    std::vector<std::vector<char>> first;
    for (int f = 1; f <= 5; ++f) first.push_back(readBytes(framePath(dir + "/out/fog.####.exr", f)));

    // Resume after frames 2 and 5 were lost: only they render, to the same bytes.
    fs::remove(framePath(dir + "/out/fog.####.exr", 2));
    fs::remove(framePath(dir + "/out/fog.####.exr", 5));
    o.skipExisting = true;
    EXPECT_EQ(run(job, o), (std::vector<S>{S::SkippedExisting, S::Rendered, S::SkippedExisting, S::SkippedExisting,
                                           S::Rendered}));
    for (int f = 1; f <= 5; ++f) {
        EXPECT_EQ(readBytes(framePath(dir + "/out/fog.####.exr", f)), first[std::size_t(f - 1)]) << "frame " << f;
    }
    // Frame 2's camera comes from frame 1 even though frame 1 was skipped.
    const Image two = readExr(framePath(dir + "/out/fog.####.exr", 2));
    EXPECT_EQ(metadataValue(two, "zeta:camera"), cameras.front());
}

TEST(Sequence, AMissingFrameIsNamedUnlessSkipped)
{
    const std::string dir = scratchFolder();
    writeFrames(dir, 4);
    fs::remove(framePath(dir + "/fog.####.vdb", 3));
    const RenderJob job = sequenceJob(dir);
    SequenceOptions o;
    o.range = FrameRange::parse("1-4");
    try {
        run(job, o);
        FAIL() << "a missing frame rendered";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("fog.0003.vdb"), std::string::npos) << e.what();
    }
    o.skipMissing = true;
    using S = FrameReport::Status;
    EXPECT_EQ(run(job, o), (std::vector<S>{S::Rendered, S::Rendered, S::SkippedMissing, S::Rendered}));
}

TEST(Sequence, RefusesPathsWithoutAFramePattern)
{
    const std::string dir = scratchFolder();
    RenderJob job = sequenceJob(dir);
    SequenceOptions o;
    job.scene.outputs = {Output{dir + "/out/still.exr", {}, {}, false}};
    EXPECT_THROW(run(job, o), InputError);
    job = sequenceJob(dir);
    job.scene.volume.file = dir + "/fog.vdb";
    EXPECT_THROW(run(job, o), InputError);
}

} // namespace frame_sequence_test
} // namespace zeta::test
