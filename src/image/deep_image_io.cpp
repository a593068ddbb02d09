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

#include <cmath>
#include <cstddef>
#include <cstdint>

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

/// The deep frame buffer over @a image's samples: a count and a pointer per pixel per channel,
/// addressed from the data window's origin (dw.min), as OpenEXR's slices are.
struct DeepBuffer {
    std::vector<unsigned int> counts;
    std::vector<char*> pointers[std::size(kChannels)];
    Imf::DeepFrameBuffer fb;

    DeepBuffer(DeepImage& image, const Imath::Box2i& dw, const Imf::ChannelList* present)
        : counts(image.pixels.size())
    {
        const std::ptrdiff_t w = image.width;
        const std::ptrdiff_t origin = std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w;
        fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data() - origin),
                                             sizeof(unsigned int), sizeof(unsigned int) * w));
        for (std::size_t c = 0; c < std::size(kChannels); ++c) {
            if (present && !present->findChannel(kChannels[c].name)) continue;
            pointers[c].resize(image.pixels.size());
            fb.insert(kChannels[c].name, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers[c].data() - origin),
                                                        sizeof(char*), sizeof(char*) * w, sizeof(DeepSample)));
        }
    }

    /// Each pixel's pointers at its samples (their count set).
    void point(DeepImage& image)
    {
        for (std::size_t p = 0; p < image.pixels.size(); ++p) {
            counts[p] = unsigned(image.pixels[p].size());
            char* first = reinterpret_cast<char*>(image.pixels[p].data());
            for (std::size_t c = 0; c < std::size(kChannels); ++c) {
                if (!pointers[c].empty()) pointers[c][p] = first ? first + kChannels[c].offset : nullptr;
            }
        }
    }
};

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

std::array<double, 4>
flattenDeep(const std::vector<DeepSample>& samples)
{
    std::array<double, 4> out{};
    for (const DeepSample& s : samples) {
        const double T = 1.0 - out[3];
        out[0] += T * s.R;
        out[1] += T * s.G;
        out[2] += T * s.B;
        out[3] += T * s.A;
    }
    return out;
}

std::vector<DeepSample>
holdOutBehind(const std::vector<DeepSample>& samples, double z)
{
    std::vector<DeepSample> front;
    for (const DeepSample& s : samples) {
        if (!(s.Z < z)) break;
        if (s.ZBack <= z) {
            front.push_back(s);
            continue;
        }
        // The straddling sample: the fraction f of its length in front of z.
        const double f = (z - s.Z) / (double(s.ZBack) - s.Z);
        const double A = -std::expm1(f * std::log1p(-double(s.A)));
        const double scale = s.A > 0.0f ? A / s.A : f;
        front.push_back(DeepSample{float(s.R * scale), float(s.G * scale), float(s.B * scale), float(A), s.Z, float(z)});
        break;
    }
    return front;
}

void
writeDeepExr(const DeepImage& image, const std::string& path, ExrCompression compression)
{
    const Imf::Compression codec = deepCodecOf(compression, path);
    writeAtomically(path, [&](const std::string& tmp) {
        try {
            const PixelRect& w = image.window;
            Imf::Header header(Imath::Box2i({0, 0}, {image.displayWidth - 1, image.displayHeight - 1}),
                               Imath::Box2i({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1}));
            header.setType(Imf::DEEPSCANLINE);
            header.compression() = codec;
            for (const DeepChannel& c : kChannels) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
            addImageAttributes(header, image.metadata, image.camera);
            // OpenEXR reads the samples through the pointers only: the image stays unchanged.
            DeepImage& samples = const_cast<DeepImage&>(image);
            DeepBuffer buffer(samples, header.dataWindow(), nullptr);
            buffer.point(samples);
            Imf::DeepScanLineOutputFile file(tmp.c_str(), header, 0);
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
        DeepBuffer buffer(image, dw, &h.channels());
        file.setFrameBuffer(buffer.fb);
        file.readPixelSampleCounts(dw.min.y, dw.max.y);
        for (std::size_t p = 0; p < image.pixels.size(); ++p) image.pixels[p].resize(buffer.counts[p]);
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
