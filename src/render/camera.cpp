#include "zeta/camera.h"

#include "core/format.h"
#include "zeta/error.h"

#include <cmath>
#include <sstream>

namespace zeta {

namespace {

/// Directions closer to parallel than this (|sin| of the angle) cannot define an image plane.
constexpr double kMinUpSine = 1e-9;

/// Where the automatic camera looks from: the +z side, so it looks along -z.
const openvdb::Vec3d kAutoViewAxis(0.0, 0.0, 1.0);

} // namespace

Camera
Camera::resolve(const CameraSettings& s, const openvdb::BBoxd& bounds, int width, int height)
{
    Camera c;
    c.mWidth = width;
    c.mHeight = height;
    c.mFov = s.fovDegrees.value_or(CameraSettings::kDefaultFovDegrees);
    c.mUp = s.up;
    const double aspect = double(width) / double(height);
    const bool hasBounds = bounds.min()[0] <= bounds.max()[0];
    const openvdb::Vec3d centre = hasBounds ? bounds.getCenter() : openvdb::Vec3d(0.0);
    const double radius = hasBounds ? std::max(0.5 * (bounds.max() - bounds.min()).length(), 1e-6) : 1.0;

    c.mLookat = s.lookat.value_or(centre);
    const double halfV = std::tan(0.5 * c.mFov * M_PI / 180.0);
    if (s.orthoWidth) {
        c.mOrthoWidth = *s.orthoWidth;
        c.mHalfWidth = 0.5 * c.mOrthoWidth;
        c.mHalfHeight = c.mHalfWidth / aspect;
    } else {
        c.mHalfHeight = halfV;
        c.mHalfWidth = halfV * aspect;
    }
    if (s.eye) {
        c.mEye = *s.eye;
    } else if (s.orthoWidth) {
        // Far enough back that the whole box is in front of the image plane.
        c.mEye = c.mLookat + kAutoViewAxis * (2.0 * radius + (c.mLookat - centre).length());
    } else {
        // The bounding sphere fits the narrower of the two fields of view; seen from a
        // look-at point off the centre, the sphere about that point holding it does.
        const double halfMin = std::atan(std::min(c.mHalfWidth, c.mHalfHeight));
        c.mEye = c.mLookat + kAutoViewAxis * ((radius + (c.mLookat - centre).length()) / std::sin(halfMin));
    }

    const openvdb::Vec3d view = c.mLookat - c.mEye;
    if (!(view.length() > 0.0)) throw InputError("camera: --eye and --lookat are the same point " + tuple(c.mEye));
    c.mForward = view.unitSafe();
    const openvdb::Vec3d right = c.mForward.cross(s.up);
    if (!(right.length() > kMinUpSine * s.up.length())) {
        throw InputError("camera: --up " + tuple(s.up) + " is parallel to the view direction " + tuple(c.mForward));
    }
    c.mRight = right.unitSafe();
    c.mUpOrtho = c.mRight.cross(c.mForward);
    return c;
}

WorldRay
Camera::ray(int i, int j) const
{
    // Screen coordinates in [-1, 1], +y up: row 0 is the top.
    const double sx = 2.0 * (i + 0.5) / mWidth - 1.0;
    const double sy = 1.0 - 2.0 * (j + 0.5) / mHeight;
    if (orthographic()) {
        return {mEye + mRight * (sx * mHalfWidth) + mUpOrtho * (sy * mHalfHeight), mForward};
    }
    const openvdb::Vec3d d = mForward + mRight * (sx * mHalfWidth) + mUpOrtho * (sy * mHalfHeight);
    return {mEye, d.unitSafe()};
}

ImageCamera
exrCameraOf(const openvdb::Vec3d& eye, const openvdb::Vec3d& forward, const openvdb::Vec3d& halfRight,
            const openvdb::Vec3d& halfUp, bool orthographic)
{
    // World to camera: p - eye in the basis (right, up, forward), for row vectors.
    const double halfWidth = halfRight.length(), halfHeight = halfUp.length();
    const openvdb::Vec3d axes[3] = {halfRight / halfWidth, halfUp / halfHeight, forward};
    openvdb::Mat4d toCamera = openvdb::Mat4d::identity();
    for (int a = 0; a < 3; ++a) {
        for (int r = 0; r < 3; ++r) toCamera(r, a) = axes[a][r];
        toCamera(3, a) = -eye.dot(axes[a]);
    }
    // Camera to NDC: x' = (1 + x / (z hw)) / 2, y' = (1 - y / (z hh)) / 2 (perspective, w = z),
    // or the same without z (orthographic, w = 1): row 0 at the top, as the pixels are.
    openvdb::Mat4d toNdc = openvdb::Mat4d::zero();
    toNdc(0, 0) = 0.5 / halfWidth;
    toNdc(1, 1) = -0.5 / halfHeight;
    toNdc(2, 2) = 1.0;
    if (orthographic) {
        toNdc(3, 0) = toNdc(3, 1) = 0.5;
        toNdc(3, 3) = 1.0;
    } else {
        toNdc(2, 0) = toNdc(2, 1) = 0.5;
        toNdc(2, 3) = 1.0;
    }
    const openvdb::Mat4d worldToNdc = toCamera * toNdc;
    ImageCamera c;
    for (int r = 0; r < 4; ++r) {
        for (int k = 0; k < 4; ++k) {
            c.worldToCamera[4 * r + k] = toCamera(r, k);
            c.worldToNDC[4 * r + k] = worldToNdc(r, k);
        }
    }
    c.screenWindowWidth = 2.0 * halfWidth;
    return c;
}

ImageCamera
Camera::exrCamera() const
{
    return exrCameraOf(mEye, mForward, mRight * mHalfWidth, mUpOrtho * mHalfHeight, orthographic());
}

std::string
Camera::describe() const
{
    std::ostringstream os;
    if (orthographic()) {
        os << "orthographic eye=" << tuple(mEye) << " lookat=" << tuple(mLookat) << " up=" << tuple(mUp)
           << " width=" << mOrthoWidth;
    } else {
        os << "perspective eye=" << tuple(mEye) << " lookat=" << tuple(mLookat) << " up=" << tuple(mUp)
           << " fov=" << mFov;
    }
    return os.str();
}

} // namespace zeta
