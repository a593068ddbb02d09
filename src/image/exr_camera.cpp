#include "image/exr_camera.h"

#include <OpenEXR/ImfStandardAttributes.h>

#include <array>

namespace zeta {

namespace {

Imath::M44f
toM44f(const std::array<double, 16>& m)
{
    Imath::M44f f;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) f[r][c] = float(m[4 * r + c]);
    }
    return f;
}

std::array<double, 16>
fromM44f(const Imath::M44f& f)
{
    std::array<double, 16> m;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m[4 * r + c] = double(f[r][c]);
    }
    return m;
}

} // namespace

void
addCameraAttributes(Imf::Header& header, const ImageCamera& camera)
{
    Imf::addWorldToCamera(header, toM44f(camera.worldToCamera));
    Imf::addWorldToNDC(header, toM44f(camera.worldToNDC));
    header.screenWindowWidth() = float(camera.screenWindowWidth);
}

std::optional<ImageCamera>
cameraAttributesOf(const Imf::Header& header)
{
    if (!Imf::hasWorldToCamera(header) || !Imf::hasWorldToNDC(header)) return std::nullopt;
    return ImageCamera{fromM44f(Imf::worldToCamera(header)), fromM44f(Imf::worldToNDC(header)),
                       double(header.screenWindowWidth())};
}

} // namespace zeta
