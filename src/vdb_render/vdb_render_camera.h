#pragma once
/// @file vdb_render_camera.h
/// @brief vdb_render's camera: OpenVDB's own PerspectiveCamera or OrthographicCamera,
/// configured as vdb_render's main.cc does (see vdb_render_model.h).

#include "zeta/camera.h"
#include "zeta/vdb_render.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/RayTracer.h>

#include <memory>

namespace zeta {

/// @brief The camera of @a s over @a film (only its width and height are read), aimed as
/// vdb_render aims it at @a grid.
/// @throw InputError where `lookat` cannot be aimed at (vdb_render silently keeps the unaimed camera).
std::unique_ptr<openvdb::tools::BaseCamera> makeVdbRenderCamera(openvdb::tools::Film& film,
                                                               const openvdb::FloatGrid& grid,
                                                               const VdbRenderSettings& s);

/// @brief The EXR camera attributes of @a camera over a @a width x @a height image, from its
/// rays at the image's centre and at the midpoints of its right and top edges.
ImageCamera exrCameraOf(const openvdb::tools::BaseCamera& camera, int width, int height, bool orthographic);

} // namespace zeta
