#include "vdb_render/vdb_render_camera.h"

#include "core/format.h"
#include "zeta/error.h"

namespace zeta {

namespace {

using openvdb::Vec3d;

/// Whether BaseCamera::lookAt can aim from @a eye at @a target: it swallows what math::aim
/// and AffineMap throw for a degenerate aim and silently keeps the unaimed camera.
bool
canAim(const Vec3d& eye, const Vec3d& target, const Vec3d& up)
{
    try {
        openvdb::Mat4d xform = openvdb::math::aim<openvdb::Mat4d>(eye - target, up);
        xform.postTranslate(eye);
        const openvdb::math::AffineMap map(xform);
        return true;
    } catch (const openvdb::ArithmeticError&) {
        return false;
    }
}

} // namespace

std::unique_ptr<openvdb::tools::BaseCamera>
makeVdbRenderCamera(openvdb::tools::Film& film, const openvdb::FloatGrid& grid, const VdbRenderSettings& s)
{
    using openvdb::tools::PerspectiveCamera;
    // vdb_render keeps these lengths (and -fov) in float, so they are rounded the same way.
    const float aperture = float(s.aperture);
    const float focal = s.fov ? float(PerspectiveCamera::fieldOfViewToFocalLength(float(*s.fov), aperture))
                              : float(s.focal);
    const float frame = float(s.frame), nearPlane = float(s.nearPlane), farPlane = float(s.farPlane);
    const Vec3d rotate = s.rotate.value_or(Vec3d(0.0));
    std::unique_ptr<openvdb::tools::BaseCamera> camera;
    if (s.camera == VdbRenderCamera::Perspective) {
        camera = std::make_unique<PerspectiveCamera>(film, rotate, s.translate, focal, aperture, nearPlane, farPlane);
    } else {
        camera = std::make_unique<openvdb::tools::OrthographicCamera>(film, rotate, s.translate, frame, nearPlane,
                                                                      farPlane);
    }
    // Neither rotate nor lookat: vdb_render aims at the centre of the active-voxel index bbox.
    const Vec3d target =
        s.lookat ? *s.lookat : grid.indexToWorld(grid.evalActiveVoxelBoundingBox().getCenter());
    if (s.lookat || !s.rotate) {
        if (!canAim(s.translate, target, s.up)) {
            throw InputError("--lookat " + str(target) + ": the camera at --translate " + str(s.translate) +
                             " cannot aim there with --up " + str(s.up) +
                             " (vdb_render would silently ignore the aim)");
        }
        camera->lookAt(target, s.up);
    }
    return camera;
}

ImageCamera
exrCameraOf(const openvdb::tools::BaseCamera& camera, int width, int height, bool orthographic)
{
    // Raster positions: (0, 0) the top-left corner of the image, (width, height) the bottom-right.
    const double w = width, h = height;
    const auto centre = camera.getRay(0, 0, 0.5 * w, 0.5 * h);
    const auto right = camera.getRay(0, 0, w, 0.5 * h), top = camera.getRay(0, 0, 0.5 * w, 0.0);
    const Vec3d forward = centre.dir().unitSafe();
    if (orthographic) {
        return zeta::exrCameraOf(centre.eye(), forward, right.eye() - centre.eye(), top.eye() - centre.eye(), true);
    }
    // Perspective rays share the eye; each direction, scaled to unit depth along the view,
    // reaches the image plane at distance 1.
    auto onPlane = [&](const Vec3d& d) { return d / d.dot(forward) - forward; };
    return zeta::exrCameraOf(centre.eye(), forward, onPlane(right.dir()), onPlane(top.dir()), false);
}

} // namespace zeta
