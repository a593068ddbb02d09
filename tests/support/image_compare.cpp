#include "support/image_compare.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <cmath>
#include <sstream>

namespace zeta::test {

std::string
ImageDifference::describe() const
{
    std::ostringstream os;
    os.precision(3);
    if (!sameSize) return "images differ in size";
    os << "max |diff| " << maxAbs << " at pixel (" << worstX << "," << worstY << ") channel " << worstChannel
       << ", rms " << rms;
    return os.str();
}

ImageDifference
compareImages(const Image& a, const Image& b)
{
    ImageDifference d;
    if (a.width != b.width || a.height != b.height) {
        d.sameSize = false;
        d.maxAbs = INFINITY;
        return d;
    }
    double sum = 0.0;
    for (std::size_t k = 0; k < a.rgba.size(); ++k) {
        const double e = std::abs(double(a.rgba[k]) - double(b.rgba[k]));
        sum += e * e;
        if (!(e <= d.maxAbs)) {
            d.maxAbs = std::isnan(e) ? INFINITY : e;
            const std::size_t p = k / 4;
            d.worstX = int(p % a.width);
            d.worstY = int(p / a.width);
            d.worstChannel = int(k % 4);
        }
    }
    d.rms = a.rgba.empty() ? 0.0 : std::sqrt(sum / a.rgba.size());
    return d;
}

double
channelMean(const Image& image, int channel)
{
    double sum = 0.0;
    for (std::size_t p = 0; p < image.rgba.size() / 4; ++p) sum += image.rgba[p * 4 + channel];
    return image.rgba.empty() ? 0.0 : sum / (image.rgba.size() / 4);
}

Image
readExr(const std::string& path)
{
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    Image image(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
    Imf::FrameBuffer fb;
    const std::size_t px = 4 * sizeof(float), row = px * image.width;
    char* base = reinterpret_cast<char*>(image.rgba.data());
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, row));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    for (auto it = file.header().begin(); it != file.header().end(); ++it) {
        if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
            image.metadata.emplace_back(it.name(), s->value());
        }
    }
    return image;
}

} // namespace zeta::test
