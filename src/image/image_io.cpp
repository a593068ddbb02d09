#include "zeta/image_io.h"

#include "image/exr_attributes.h"
#include "zeta/error.h"
#include "zeta/files.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfThreading.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace zeta {

namespace {

Imf::Compression
codecOf(ExrCompression c)
{
    switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::Dwaa: return Imf::DWAA_COMPRESSION;
    case ExrCompression::Dwab: return Imf::DWAB_COMPRESSION;
    }
    return Imf::ZIP_COMPRESSION;
}

/// A row-major 4x4 as OpenEXR's matrix attributes hold it (floats).
} // namespace

void
writeExr(const Image& image, const std::string& path, int threads, const ExrFormat& format)
{
    writeAtomically(path, [&](const std::string& tmp) {
        try {
            // A part of an image (a farm tile) is its data window inside the display window.
            const PixelRect& w = image.window;
            const Imath::Box2i display({0, 0}, {image.displayWidth - 1, image.displayHeight - 1});
            const Imath::Box2i data({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1});
            Imf::Header header(display, data);
            header.compression() = codecOf(format.compression);
            const Imf::PixelType type = format.half ? Imf::HALF : Imf::FLOAT;
            for (const char* c : {"R", "G", "B", "A"}) header.channels().insert(c, Imf::Channel(type));
            for (const auto& layer : image.layers) header.channels().insert(layer.first, Imf::Channel(type));
            addImageAttributes(header, image.metadata, image.camera);

            // The frame buffer holds the file's type: OpenEXR's writer converts none, so half
            // channels are rounded here (Imath's round to nearest even), into copies.
            std::vector<std::vector<Imath::half>> halves;
            auto source = [&](const std::vector<float>& values) -> const char* {
                if (!format.half) return reinterpret_cast<const char*>(values.data());
                halves.emplace_back(values.begin(), values.end());
                return reinterpret_cast<const char*>(halves.back().data());
            };
            halves.reserve(1 + image.layers.size());
            const std::size_t size = format.half ? sizeof(Imath::half) : sizeof(float);
            Imf::FrameBuffer fb;
            const std::size_t px = 4 * size, row = px * image.width;
            // Slices are addressed from the data window's origin.
            const std::ptrdiff_t origin = std::ptrdiff_t(w.x0) + std::ptrdiff_t(w.y0) * image.width;
            char* base = const_cast<char*>(source(image.rgba)) - origin * std::ptrdiff_t(px);
            const char* names[4] = {"R", "G", "B", "A"};
            for (int c = 0; c < 4; ++c) fb.insert(names[c], Imf::Slice(type, base + c * size, px, row));
            for (const auto& [name, values] : image.layers) {
                char* layerBase = const_cast<char*>(source(values)) - origin * std::ptrdiff_t(size);
                fb.insert(name, Imf::Slice(type, layerBase, size, size * image.width));
            }

            // Why threads: zlib on a 1920x1080 RGBA image took a tenth of a second on one. The
            // blocks go to OpenEXR's global pool, which has none unless asked; it is raised to
            // @a threads, never lowered below what the caller (or a pipeline) set.
            if (threads > 1 && Imf::globalThreadCount() < threads) Imf::setGlobalThreadCount(threads);
            Imf::OutputFile file(tmp.c_str(), header, threads > 1 ? threads : 0);
            file.setFrameBuffer(fb);
            file.writePixels(image.height);
        } catch (const std::exception& e) {
            throw InputError(path + ": cannot write EXR (" + e.what() + ")");
        }
    });
}

ExrFormat
exrFormatOf(const std::string& path)
{
    try {
        // The first part's header: a deep file's too, which InputFile does not open.
        Imf::MultiPartInputFile file(path.c_str());
        const Imf::Header& h = file.header(0);
        ExrFormat f;
        const Imf::Channel* r = h.channels().findChannel("R");
        const auto first = h.channels().begin();
        if (!r && first != h.channels().end()) r = &first.channel();
        f.half = r && r->type == Imf::HALF;
        for (const auto& c : Choices<ExrCompression>::entries) {
            if (codecOf(c.value) == h.compression()) f.compression = c.value;
        }
        return f;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read EXR (" + e.what() + ")");
    }
}

Image
readExr(const std::string& path)
{
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const Imath::Box2i display = file.header().displayWindow();
        // zeta writes display windows from (0, 0); another writer's origin shifts both.
        const PixelRect window{dw.min.x - display.min.x, dw.min.y - display.min.y, dw.max.x - display.min.x + 1,
                               dw.max.y - display.min.y + 1};
        Image image(display.max.x - display.min.x + 1, display.max.y - display.min.y + 1, window);
        Imf::FrameBuffer fb;
        const std::size_t px = 4 * sizeof(float), row = px * image.width;
        // Slices are addressed from the data window's origin, which need not be (0, 0).
        char* base = reinterpret_cast<char*>(image.rgba.data()) - dw.min.x * px - dw.min.y * row;
        const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, row));
        // Every other full-resolution channel is a layer (the AOVs writeExr wrote), in the file's order.
        const Imf::ChannelList& channels = file.header().channels();
        for (auto c = channels.begin(); c != channels.end(); ++c) {
            const std::string name = c.name();
            const bool rgba = name == "R" || name == "G" || name == "B" || name == "A";
            if (rgba || c.channel().xSampling != 1 || c.channel().ySampling != 1) continue;
            image.layers.emplace_back(name, std::vector<float>(std::size_t(image.width) * image.height, 0.0f));
        }
        for (auto& [name, values] : image.layers) {
            char* layerBase = reinterpret_cast<char*>(values.data()) - dw.min.x * sizeof(float) -
                              dw.min.y * sizeof(float) * image.width;
            fb.insert(name, Imf::Slice(Imf::FLOAT, layerBase, sizeof(float), sizeof(float) * image.width));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        readImageAttributes(file.header(), image.metadata, image.camera);
        return image;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read EXR (" + e.what() + ")");
    }
}

double
linearToSrgb(double v)
{
    v = std::clamp(std::isnan(v) ? 0.0 : v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

void
writePng(const Image& image, const std::string& path)
{
    std::vector<unsigned char> rgb(std::size_t(image.width) * image.height * 3);
    for (std::size_t p = 0; p < std::size_t(image.width) * image.height; ++p) {
        for (int c = 0; c < 3; ++c) {
            rgb[p * 3 + c] = static_cast<unsigned char>(std::lround(255.0 * linearToSrgb(image.rgba[p * 4 + c])));
        }
    }
    writeAtomically(path, [&](const std::string& tmp) {
        png_image png{};
        png.version = PNG_IMAGE_VERSION;
        png.width = png_uint_32(image.width);
        png.height = png_uint_32(image.height);
        png.format = PNG_FORMAT_RGB;
        if (!png_image_write_to_file(&png, tmp.c_str(), 0, rgb.data(), 0, nullptr)) {
            const std::string why = png.message;
            png_image_free(&png);
            throw InputError(path + ": cannot write PNG (" + why + ")");
        }
    });
}

} // namespace zeta
