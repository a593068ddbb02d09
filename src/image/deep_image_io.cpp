#include "zeta/deep_image.h"

#include "image/exr_attributes.h"
#include "zeta/error.h"
#include "zeta/files.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDeepFrameBuffer.h>
#include <OpenEXR/ImfDeepScanLineInputFile.h>
#include <OpenEXR/ImfDeepScanLineOutputFile.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfThreading.h>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace zeta {

namespace {

/// The channels, in file order, and where each sits in a DeepSample.
struct DeepChannel {
    const char* name;
    std::size_t offset;
};
constexpr DeepChannel kChannels[] = {
    {"R", offsetof(DeepSample, R)}, {"G", offsetof(DeepSample, G)},         {"B", offsetof(DeepSample, B)},
    {"A", offsetof(DeepSample, A)}, {"Z", offsetof(DeepSample, Z)}, {"ZBack", offsetof(DeepSample, ZBack)},
};

/// Whether @a name is one of the sample's own channels.
bool
isSampleChannel(const char* name)
{
    for (const DeepChannel& c : kChannels) {
        if (std::string_view(c.name) == name) return true;
    }
    return false;
}

/// The deep frame buffer over @a image's samples and layer values: a count and a pointer per
/// pixel per channel, addressed from the data window's origin (dw.min), as OpenEXR's slices are.
struct DeepBuffer {
    std::vector<unsigned int> counts;
    std::vector<std::vector<char*>> pointers;  ///< the sample's channels, then the layers
    Imf::DeepFrameBuffer fb;

    DeepBuffer(DeepImage& image, const Imath::Box2i& dw, const Imf::ChannelList* present)
        : counts(image.pixels.size()), pointers(std::size(kChannels) + image.layers.size())
    {
        const std::ptrdiff_t w = image.width;
        const std::ptrdiff_t origin = std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w;
        fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data() - origin),
                                             sizeof(unsigned int), sizeof(unsigned int) * w));
        auto insert = [&](const char* name, std::size_t c, std::size_t sampleStride) {
            pointers[c].resize(image.pixels.size());
            fb.insert(name, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers[c].data() - origin),
                                           sizeof(char*), sizeof(char*) * w, sampleStride));
        };
        for (std::size_t c = 0; c < std::size(kChannels); ++c) {
            if (!present || present->findChannel(kChannels[c].name)) insert(kChannels[c].name, c, sizeof(DeepSample));
        }
        for (std::size_t l = 0; l < image.layers.size(); ++l) {
            insert(image.layers[l].c_str(), std::size(kChannels) + l, sizeof(float) * image.layers.size());
        }
    }

    /// Each pixel's pointers at its samples and layer values (their count set).
    void point(DeepImage& image)
    {
        for (std::size_t p = 0; p < image.pixels.size(); ++p) {
            counts[p] = unsigned(image.pixels[p].size());
            char* first = reinterpret_cast<char*>(image.pixels[p].data());
            for (std::size_t c = 0; c < std::size(kChannels); ++c) {
                if (!pointers[c].empty()) pointers[c][p] = first ? first + kChannels[c].offset : nullptr;
            }
            float* values = image.layerValues[p].data();
            for (std::size_t l = 0; l < image.layers.size(); ++l) {
                pointers[std::size(kChannels) + l][p] = values ? reinterpret_cast<char*>(values + l) : nullptr;
            }
        }
    }
};

/// Throws unless every pixel holds its samples' layer values.
void
checkLayerValues(const DeepImage& image, const std::string& path)
{
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        if (image.layerValues[p].size() != image.pixels[p].size() * image.layers.size()) {
            throw InputError(path + ": deep pixel " + std::to_string(p) + " holds " +
                             std::to_string(image.layerValues[p].size()) + " layer values for " +
                             std::to_string(image.pixels[p].size()) + " samples of " +
                             std::to_string(image.layers.size()) + " layers");
        }
    }
}

Imf::Compression
deepCodecOf(ExrCompression c, const std::string& path)
{
    switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip:
    case ExrCompression::Piz:
    case ExrCompression::Dwaa:
    case ExrCompression::Dwab: break;
    }
    throw InputError(path + ": a deep EXR takes --exr-compression none or zips (OpenEXR codes deep data with no other), not " + std::string(nameOf(c)));
}

} // namespace

void
writeDeepExr(const DeepImage& image, const std::string& path, ExrCompression compression, int threads)
{
    const Imf::Compression codec = deepCodecOf(compression, path);
    checkLayerValues(image, path);
    writeAtomically(path, [&](const std::string& tmp) {
        try {
            const PixelRect& w = image.window;
            Imf::Header header(Imath::Box2i({0, 0}, {image.displayWidth - 1, image.displayHeight - 1}),
                               Imath::Box2i({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1}));
            header.setType(Imf::DEEPSCANLINE);
            header.compression() = codec;
            for (const DeepChannel& c : kChannels) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
            for (const std::string& l : image.layers) header.channels().insert(l, Imf::Channel(Imf::FLOAT));
            addImageAttributes(header, image.metadata, image.camera);
            // OpenEXR reads the samples through the pointers only: the image stays unchanged.
            DeepImage& samples = const_cast<DeepImage&>(image);
            DeepBuffer buffer(samples, header.dataWindow(), nullptr);
            buffer.point(samples);
            // Why threads: zips over a 640x480 deep image of 2 M samples took 0.4 s on one.
            if (threads > 1 && Imf::globalThreadCount() < threads) Imf::setGlobalThreadCount(threads);
            Imf::DeepScanLineOutputFile file(tmp.c_str(), header, threads > 1 ? threads : 0);
            file.setFrameBuffer(buffer.fb);
            file.writePixels(image.height);
        } catch (const std::exception& e) {
            throw InputError(path + ": cannot write deep EXR (" + e.what() + ")");
        }
    });
}

DeepImage
readDeepExr(const std::string& path)
{
    try {
        Imf::DeepScanLineInputFile file(path.c_str());
        const Imf::Header& h = file.header();
        const Imath::Box2i dw = h.dataWindow(), display = h.displayWindow();
        const PixelRect window{dw.min.x - display.min.x, dw.min.y - display.min.y, dw.max.x - display.min.x + 1,
                               dw.max.y - display.min.y + 1};
        DeepImage image(display.max.x - display.min.x + 1, display.max.y - display.min.y + 1, window);
        for (auto c = h.channels().begin(); c != h.channels().end(); ++c) {
            if (!isSampleChannel(c.name())) image.layers.emplace_back(c.name());
        }
        DeepBuffer buffer(image, dw, &h.channels());
        file.setFrameBuffer(buffer.fb);
        file.readPixelSampleCounts(dw.min.y, dw.max.y);
        for (std::size_t p = 0; p < image.pixels.size(); ++p) {
            image.pixels[p].resize(buffer.counts[p]);
            image.layerValues[p].resize(std::size_t(buffer.counts[p]) * image.layers.size());
        }
        // The pointers go into the arrays the frame buffer already names: setting it again
        // would forget the counts just read.
        buffer.point(image);
        file.readPixels(dw.min.y, dw.max.y);
        readImageAttributes(h, image.metadata, image.camera);
        return image;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read deep EXR (" + e.what() + ")");
    }
}

bool
isDeepExr(const std::string& path)
{
    try {
        Imf::MultiPartInputFile file(path.c_str());
        return file.parts() > 0 && file.header(0).hasType() && Imf::isDeepData(file.header(0).type());
    } catch (const std::exception&) {
        return false;
    }
}

} // namespace zeta
