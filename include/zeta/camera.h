#pragma once
/// @file camera.h
/// @brief Perspective and orthographic cameras in world space.

#include "zeta/image.h"

#include <openvdb/openvdb.h>

#include <limits>
#include <optional>

namespace zeta {

/// @brief What the user asked of the camera; unset parts are framed automatically.
struct CameraSettings {
    std::optional<openvdb::Vec3d> eye;     ///< world position; unset: frame the volume
    std::optional<openvdb::Vec3d> lookat;  ///< world point; unset: centre of the volume
    openvdb::Vec3d up{0.0, 1.0, 0.0};      ///< world direction that points up in the image
    /// The vertical field of view when none is given, degrees.
    static constexpr double kDefaultFovDegrees = 40.0;
    /// Vertical field of view in degrees (perspective only); unset: kDefaultFovDegrees.
    std::optional<double> fovDegrees;
    std::optional<double> orthoWidth;      ///< world width of the view: orthographic camera
    /// The clip planes: only the volume between these world distances along the view axis
    /// (from the eye; orthographic: from its image plane) renders.
    double clipNear = 0.0;
    double clipFar = std::numeric_limits<double>::infinity();
};

/// @brief The EXR camera attributes (ImageCamera) of a camera at @a eye looking along the unit
/// @a forward, whose image spans eye + forward + [-1, 1] halfRight + [-1, 1] halfUp at distance
/// 1 (perspective), or eye + [-1, 1] halfRight + [-1, 1] halfUp across the view (orthographic),
/// halfUp toward the image's top; world units.
ImageCamera exrCameraOf(const openvdb::Vec3d& eye, const openvdb::Vec3d& forward, const openvdb::Vec3d& halfRight,
                        const openvdb::Vec3d& halfUp, bool orthographic);

/// A world-space ray: origin and unit direction.
struct WorldRay {
    openvdb::Vec3d origin, dir;
};

/// @brief A resolved camera: pixel (i, j) of a W x H image is sampled through its centre
/// ((i + 1/2) / W, (j + 1/2) / H); row 0 is the top of the image.
class Camera {
public:
    /// @brief Resolve @a settings for an image of @a width x @a height framing @a bounds.
    /// @details Without an eye, the camera looks along -z at the box centre from where the
    /// box's bounding sphere just fits the field of view (orthographic: the width fits it).
    /// A look-at point off the centre grows the sphere by its distance from the centre.
    /// @throw InputError for a degenerate setup (eye on the look-at point, up along the view).
    static Camera resolve(const CameraSettings& settings, const openvdb::BBoxd& bounds, int width, int height);

    WorldRay ray(int i, int j) const;

    const openvdb::Vec3d& eye() const { return mEye; }
    const openvdb::Vec3d& lookat() const { return mLookat; }
    const openvdb::Vec3d& up() const { return mUp; }
    /// The unit view axis: depths "along the view axis" are distances along it from the eye.
    const openvdb::Vec3d& forward() const { return mForward; }
    double fovDegrees() const { return mFov; }
    bool orthographic() const { return mOrthoWidth > 0.0; }
    double orthoWidth() const { return mOrthoWidth; }
    /// "perspective eye=(x,y,z) lookat=(...) up=(...) fov=40"
    std::string describe() const;
    /// The camera as an EXR's standard attributes hold it: pixel (i, j)'s ray maps to NDC
    /// ((i + 1/2) / W, (j + 1/2) / H).
    ImageCamera exrCamera() const;

private:
    openvdb::Vec3d mEye, mLookat, mUp;
    openvdb::Vec3d mForward, mRight, mUpOrtho;  // orthonormal basis
    double mFov = 40.0, mOrthoWidth = 0.0;
    double mHalfWidth = 0.0, mHalfHeight = 0.0;  // of the image plane at distance 1 (ortho: world)
    int mWidth = 1, mHeight = 1;
};

} // namespace zeta
