#include "zeta/image_difference.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace zeta {

std::string
ImageDifference::describe() const
{
    if (!sameSize) return "images differ in size";
    std::ostringstream os;
    os.precision(3);
    os << "max |diff| " << maxAbs << " at pixel (" << worstX << "," << worstY << ") channel " << worstChannel
       << ", rms " << rms;
    return os.str();
}

ImageDifference
compareImages(const Image& a, const Image& b)
{
    ImageDifference d;
    // Parts of images compare only when they are the same part.
    if (a.width != b.width || a.height != b.height || a.window != b.window || a.displayWidth != b.displayWidth ||
        a.displayHeight != b.displayHeight) {
        d.sameSize = false;
        d.maxAbs = std::numeric_limits<double>::infinity();
        return d;
    }
    double sum = 0.0;
    for (std::size_t k = 0; k < a.rgba.size(); ++k) {
        double e = std::abs(double(a.rgba[k]) - double(b.rgba[k]));
        // A NaN on one side only is as different as it gets; NaN on both is no difference.
        if (std::isnan(e)) e = std::isnan(a.rgba[k]) && std::isnan(b.rgba[k]) ? 0.0 : std::numeric_limits<double>::infinity();
        sum += e * e;
        const int c = int(k % 4);
        d.maxAbsPerChannel[c] = std::max(d.maxAbsPerChannel[c], e);
        if (e > d.maxAbs || d.worstX < 0) {
            d.maxAbs = e;
            const std::size_t p = k / 4;
            d.worstX = a.window.x0 + int(p % a.width);
            d.worstY = a.window.y0 + int(p / a.width);
            d.worstChannel = c;
        }
    }
    d.rms = a.rgba.empty() ? 0.0 : std::sqrt(sum / double(a.rgba.size()));
    return d;
}

double
channelMean(const Image& image, int channel)
{
    const std::size_t pixels = image.rgba.size() / 4;
    double sum = 0.0;
    for (std::size_t p = 0; p < pixels; ++p) sum += image.rgba[p * 4 + channel];
    return pixels == 0 ? 0.0 : sum / double(pixels);
}

} // namespace zeta
