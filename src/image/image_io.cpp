#include "zeta/image_io.h"

#include "zeta/error.h"
#include "zeta/files.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace zeta {

void
writeExr(const Image& image, const std::string& path, int threads)
{
    writeAtomically(path, [&](const std::string& tmp) {
        try {
            // A part of an image (a farm tile) is its data window inside the display window.
            const PixelRect& w = image.window;
            const Imath::Box2i display({0, 0}, {image.displayWidth - 1, image.displayHeight - 1});
            const Imath::Box2i data({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1});
            Imf::Header header(display, data);
            header.compression() = Imf::ZIP_COMPRESSION;
            for (const char* c : {"R", "G", "B", "A"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
            for (const auto& layer : image.layers) header.channels().insert(layer.first, Imf::Channel(Imf::FLOAT));
            for (const auto& [key, value] : image.metadata) header.insert(key, Imf::StringAttribute(value));

            Imf::FrameBuffer fb;
            const std::size_t px = 4 * sizeof(float), row = px * image.width;
            // Slices are addressed from the data window's origin.
            const std::ptrdiff_t origin = std::ptrdiff_t(w.x0) + std::ptrdiff_t(w.y0) * image.width;
            char* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgba.data())) - origin * std::ptrdiff_t(px);
            const char* names[4] = {"R", "G", "B", "A"};
            for (int c = 0; c < 4; ++c) fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, row));
            for (const auto& [name, values] : image.layers) {
                char* layerBase = const_cast<char*>(reinterpret_cast<const char*>(values.data())) -
                                  origin * std::ptrdiff_t(sizeof(float));
                fb.insert(name, Imf::Slice(Imf::FLOAT, layerBase, sizeof(float), sizeof(float) * image.width));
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
        for (auto it = file.header().begin(); it != file.header().end(); ++it) {
            if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
                image.metadata.emplace_back(it.name(), s->value());
            }
        }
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
