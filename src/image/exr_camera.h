#pragma once
/// @file exr_camera.h
/// @brief An image's camera (ImageCamera) as OpenEXR's standard attributes, for the flat and
/// the deep writers and readers.

#include "zeta/image.h"

#include <OpenEXR/ImfHeader.h>

#include <optional>

namespace zeta {

/// Adds worldToCamera, worldToNDC (floats, as the standard has them) and the screen window.
void addCameraAttributes(Imf::Header& header, const ImageCamera& camera);

/// The camera a header holds, if it has both matrices.
std::optional<ImageCamera> cameraAttributesOf(const Imf::Header& header);

} // namespace zeta
