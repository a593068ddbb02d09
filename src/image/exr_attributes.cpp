#include "image/exr_attributes.h"

#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <array>
#include <string_view>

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
addImageAttributes(Imf::Header& header, const ImageMetadata& metadata, const std::optional<ImageCamera>& camera)
{
    for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
    if (!camera) return;
    Imf::addWorldToCamera(header, toM44f(camera->worldToCamera));
    Imf::addWorldToNDC(header, toM44f(camera->worldToNDC));
    header.screenWindowWidth() = float(camera->screenWindowWidth);
}

void
readImageAttributes(const Imf::Header& header, ImageMetadata& metadata, std::optional<ImageCamera>& camera)
{
    for (auto it = header.begin(); it != header.end(); ++it) {
        if (std::string_view(it.name()) == "type") continue;
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
            metadata.emplace_back(it.name(), s->value());
        }
    }
    camera.reset();
    if (Imf::hasWorldToCamera(header) && Imf::hasWorldToNDC(header)) {
        camera = ImageCamera{fromM44f(Imf::worldToCamera(header)), fromM44f(Imf::worldToNDC(header)),
                             double(header.screenWindowWidth())};
    }
}

} // namespace zeta
