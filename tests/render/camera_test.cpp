/// Camera::resolve: pixel centres, row 0 at the top, the vertical field of view, parallel
/// orthographic rays, automatic framing and the setups it refuses.

#include "support/row_vector.h"
#include "zeta/camera.h"
#include "zeta/error.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>
#include <string>

namespace zeta {
namespace camera_test {

using openvdb::BBoxd;
using openvdb::Vec3d;

/// Agreement of directions and screen coordinates computed two ways: a few roundings of
/// O(1) values, far below a pixel of any image here.
constexpr double kTolerance = 1e-12;
/// How far past the image edge a corner may project through rounding: a box corner on the
/// bounding sphere can touch the inscribed cone exactly.
constexpr double kEdgeSlack = 1e-9;

double
degrees(double radians)
{
    return radians * 180.0 / M_PI;
}

double
angleBetween(const Vec3d& a, const Vec3d& b)
{
    return std::atan2(a.cross(b).length(), a.dot(b));
}

/// Where a world point lands on the screen of a camera, in [-1, 1]^2 with +y up, from the
/// camera's own parameters (the pinhole and parallel projections the header describes).
struct ScreenPoint {
    double x, y, depth;
    bool inside(double slack) const
    {
        return depth > 0.0 && std::abs(x) <= 1.0 + slack && std::abs(y) <= 1.0 + slack;
    }
};

ScreenPoint
project(const Camera& c, int width, int height, const Vec3d& p)
{
    const Vec3d forward = (c.lookat() - c.eye()).unit();
    const Vec3d right = forward.cross(c.up()).unit();
    const Vec3d up = right.cross(forward);
    const double aspect = double(width) / height;
    const Vec3d v = p - c.eye();
    const double depth = v.dot(forward);
    if (c.orthographic()) {
        const double halfW = 0.5 * c.orthoWidth(), halfH = halfW / aspect;
        return {v.dot(right) / halfW, v.dot(up) / halfH, depth};
    }
    const double halfH = std::tan(0.5 * c.fovDegrees() * M_PI / 180.0), halfW = halfH * aspect;
    return {v.dot(right) / (depth * halfW), v.dot(up) / (depth * halfH), depth};
}

/// Screen coordinates of the centre of pixel (i, j): row 0 at the top.
double
screenX(int i, int width)
{
    return 2.0 * (i + 0.5) / width - 1.0;
}

double
screenY(int j, int height)
{
    return 1.0 - 2.0 * (j + 0.5) / height;
}

CameraSettings
lookingFrom(const Vec3d& eye, const Vec3d& lookat)
{
    CameraSettings s;
    s.eye = eye;
    s.lookat = lookat;
    return s;
}

const BBoxd kUnitBox(Vec3d(0.0), Vec3d(1.0));

TEST(Camera, CentrePixelRayPointsAtLookat)
{
    const Vec3d eye(3.0, -2.0, 10.0), lookat(1.0, 1.0, 1.0);
    const Vec3d forward = (lookat - eye).unit();
    // Odd sizes have a pixel whose centre is the image centre.
    const Camera c = Camera::resolve(lookingFrom(eye, lookat), kUnitBox, 101, 51);
    const WorldRay r = c.ray(50, 25);
    EXPECT_EQ(r.origin, eye);
    EXPECT_NEAR((r.dir - forward).length(), 0.0, kTolerance) << r.dir << " vs " << forward;
    EXPECT_NEAR(r.dir.length(), 1.0, kTolerance);

    CameraSettings ortho = lookingFrom(eye, lookat);
    ortho.orthoWidth = 4.0;
    const WorldRay o = Camera::resolve(ortho, kUnitBox, 101, 51).ray(50, 25);
    EXPECT_NEAR((o.dir - forward).length(), 0.0, kTolerance);
    // The centre ray passes through the look-at point.
    EXPECT_NEAR((lookat - o.origin).cross(o.dir).length(), 0.0, kTolerance * (lookat - eye).length());
}

TEST(Camera, RowZeroIsTopColumnZeroIsLeft)
{
    // An up that is not perpendicular to the view: the image's up is its projection.
    CameraSettings s = lookingFrom(Vec3d(0.0, 5.0, 10.0), Vec3d(0.0));
    s.up = Vec3d(0.0, 1.0, 0.0);
    const int W = 8, H = 6;
    const Camera c = Camera::resolve(s, kUnitBox, W, H);
    const Vec3d forward = (c.lookat() - c.eye()).unit();
    const Vec3d right = forward.cross(s.up).unit();
    const Vec3d up = right.cross(forward);
    ASSERT_GT(up.dot(s.up), 0.0);
    for (int i = 0; i < W; ++i) {
        EXPECT_GT(c.ray(i, 0).dir.dot(up), 0.0) << "row 0 looks up, column " << i;
        EXPECT_LT(c.ray(i, H - 1).dir.dot(up), 0.0) << "the last row looks down, column " << i;
    }
    for (int j = 0; j < H; ++j) {
        EXPECT_LT(c.ray(0, j).dir.dot(right), 0.0) << "column 0 looks left, row " << j;
        EXPECT_GT(c.ray(W - 1, j).dir.dot(right), 0.0) << "the last column looks right, row " << j;
    }
}

TEST(Camera, RaysPassThroughPixelCentres)
{
    // fov 90: the image plane at distance 1 spans [-aspect, aspect] x [-1, 1].
    CameraSettings s = lookingFrom(Vec3d(0.0), Vec3d(0.0, 0.0, -1.0));
    s.fovDegrees = 90.0;
    const int W = 4, H = 2;
    const Camera c = Camera::resolve(s, kUnitBox, W, H);
    for (int j = 0; j < H; ++j) {
        for (int i = 0; i < W; ++i) {
            const Vec3d d = c.ray(i, j).dir;
            ASSERT_LT(d[2], 0.0);
            EXPECT_NEAR(d[0] / -d[2], screenX(i, W) * 2.0, kTolerance) << "pixel " << i << "," << j;
            EXPECT_NEAR(d[1] / -d[2], screenY(j, H), kTolerance) << "pixel " << i << "," << j;
        }
    }
    // The centres are not the corners: column 0 is at -3/4 of the half width, not -1.
    EXPECT_NEAR(c.ray(0, 0).dir[0] / -c.ray(0, 0).dir[2], -1.5, kTolerance);
}

TEST(Camera, FovIsVerticalAngleBetweenOuterEdges)
{
    for (const double fov : {10.0, 40.0, 90.0, 150.0}) {
        CameraSettings s = lookingFrom(Vec3d(1.0, 2.0, 3.0), Vec3d(1.0, 2.0, -7.0));
        s.fovDegrees = fov;
        const double half = std::tan(0.5 * fov * M_PI / 180.0);
        // The outer rows' centres lie half a pixel inside the edges.
        for (const int H : {2, 11, 1001}) {
            const Camera tall = Camera::resolve(s, kUnitBox, 3, H);
            const double rows = angleBetween(tall.ray(1, 0).dir, tall.ray(1, H - 1).dir);
            EXPECT_NEAR(degrees(rows), degrees(2.0 * std::atan(half * (1.0 - 1.0 / H))), kTolerance)
                << "fov " << fov << ", height " << H;
        }
        // A wide image keeps the vertical angle; the horizontal one grows with the aspect.
        const int W = 401, H = 101;
        const Camera wide = Camera::resolve(s, kUnitBox, W, H);
        const double aspect = double(W) / H;
        EXPECT_NEAR(angleBetween(wide.ray(200, 0).dir, wide.ray(200, H - 1).dir),
                    2.0 * std::atan(half * (1.0 - 1.0 / H)), kTolerance);
        EXPECT_NEAR(angleBetween(wide.ray(0, 50).dir, wide.ray(W - 1, 50).dir),
                    2.0 * std::atan(half * aspect * (1.0 - 1.0 / W)), kTolerance);
    }
}

TEST(Camera, OrthographicRaysAreParallelAndSpanWidth)
{
    CameraSettings s = lookingFrom(Vec3d(2.0, 1.0, 10.0), Vec3d(2.0, 1.0, 0.0));
    s.orthoWidth = 6.0;
    const int W = 60, H = 30;
    const Camera c = Camera::resolve(s, kUnitBox, W, H);
    ASSERT_TRUE(c.orthographic());
    for (int j = 0; j < H; j += 7) {
        for (int i = 0; i < W; i += 7) EXPECT_EQ(c.ray(i, j).dir, Vec3d(0.0, 0.0, -1.0)) << i << "," << j;
    }
    // Outer pixel centres are half a pixel in from the edges of the 6 x 3 view.
    const Vec3d across = c.ray(W - 1, 0).origin - c.ray(0, 0).origin;
    EXPECT_NEAR(across[0], 6.0 * (1.0 - 1.0 / W), kTolerance);
    EXPECT_NEAR(across[1], 0.0, kTolerance);
    const Vec3d down = c.ray(0, H - 1).origin - c.ray(0, 0).origin;
    EXPECT_NEAR(down[1], -3.0 * (1.0 - 1.0 / H), kTolerance) << "row 0 is the top";
    // The view is centred on the eye.
    const Vec3d mid = 0.5 * (c.ray(0, 0).origin + c.ray(W - 1, H - 1).origin);
    EXPECT_NEAR((mid - Vec3d(2.0, 1.0, 10.0)).length(), 0.0, kTolerance);
}

TEST(Camera, ProjectionHelperAgreesWithRays)
{
    // The framing test below trusts project(); it must invert ray() for both kinds of camera.
    CameraSettings s = lookingFrom(Vec3d(-4.0, 3.0, 9.0), Vec3d(0.5, -1.0, 0.0));
    const int W = 7, H = 5;
    for (const bool ortho : {false, true}) {
        if (ortho) s.orthoWidth = 3.0;
        const Camera c = Camera::resolve(s, kUnitBox, W, H);
        for (int j = 0; j < H; ++j) {
            for (int i = 0; i < W; ++i) {
                const WorldRay r = c.ray(i, j);
                const ScreenPoint p = project(c, W, H, r.origin + r.dir * 7.25);
                EXPECT_NEAR(p.x, screenX(i, W), kTolerance) << (ortho ? "ortho " : "") << i << "," << j;
                EXPECT_NEAR(p.y, screenY(j, H), kTolerance) << (ortho ? "ortho " : "") << i << "," << j;
            }
        }
    }
}

/// Boxes of awkward shapes and places, and image shapes, for automatic framing.
const BBoxd kBoxes[] = {
    BBoxd(Vec3d(-1.0, -2.0, -3.0), Vec3d(4.0, 5.0, 6.0)),  BBoxd(Vec3d(0.0), Vec3d(100.0, 1.0, 1.0)),
    BBoxd(Vec3d(0.0), Vec3d(1.0, 100.0, 1.0)),             BBoxd(Vec3d(0.0), Vec3d(1.0, 1.0, 100.0)),
    BBoxd(Vec3d(1000.0, -500.0, 20.0), Vec3d(1010.0, -490.0, 25.0)), BBoxd(Vec3d(3.0), Vec3d(3.0)),
};
const int kSizes[][2] = {{64, 48}, {200, 50}, {50, 200}, {1, 1}};

void
expectCornersInside(const CameraSettings& s, const BBoxd& box, int W, int H)
{
    const Camera c = Camera::resolve(s, box, W, H);
    for (int k = 0; k < 8; ++k) {
        const Vec3d corner((k & 1) ? box.max()[0] : box.min()[0], (k & 2) ? box.max()[1] : box.min()[1],
                           (k & 4) ? box.max()[2] : box.min()[2]);
        const ScreenPoint p = project(c, W, H, corner);
        EXPECT_TRUE(p.inside(kEdgeSlack)) << "corner " << corner << " of " << box << " lands at (" << p.x << ", "
                                          << p.y << ") depth " << p.depth << "; " << W << "x" << H << " "
                                          << c.describe();
    }
}

TEST(Camera, AutoFramingKeepsWholeBoxInImage)
{
    for (const BBoxd& box : kBoxes) {
        for (const auto& size : kSizes) {
            for (const double fov : {10.0, 40.0, 120.0}) {
                CameraSettings s;
                s.fovDegrees = fov;
                expectCornersInside(s, box, size[0], size[1]);
                const Camera c = Camera::resolve(s, box, size[0], size[1]);
                EXPECT_EQ(c.lookat(), box.getCenter());
                EXPECT_GT(c.eye()[2], box.max()[2]) << "the automatic camera looks along -z from the +z side";
            }
        }
    }
}

TEST(Camera, AutoFramingWithOffCentreLookatKeepsWholeBoxInImage)
{
    // Only the eye is framed automatically: the look-at point the user gave stays.
    for (const BBoxd& box : kBoxes) {
        const Vec3d extent = box.max() - box.min();
        for (const Vec3d& offset : {Vec3d(0.5, 0.0, 0.0), Vec3d(0.0, -0.5, 0.0), Vec3d(0.0, 0.0, 2.0)}) {
            CameraSettings s;
            s.lookat = box.getCenter() + Vec3d(offset[0] * extent[0], offset[1] * extent[1],
                                               offset[2] * extent[2]) + offset;
            for (const auto& size : kSizes) expectCornersInside(s, box, size[0], size[1]);
        }
    }
}

TEST(Camera, AutoFramedOrthographicCameraIsInFrontOfWholeBox)
{
    for (const BBoxd& box : kBoxes) {
        CameraSettings s;
        s.orthoWidth = 1.0;
        const Camera c = Camera::resolve(s, box, 64, 48);
        EXPECT_EQ(c.ray(0, 0).dir, Vec3d(0.0, 0.0, -1.0));
        for (int k = 0; k < 8; ++k) {
            const Vec3d corner((k & 1) ? box.max()[0] : box.min()[0], (k & 2) ? box.max()[1] : box.min()[1],
                               (k & 4) ? box.max()[2] : box.min()[2]);
            EXPECT_GT(project(c, 64, 48, corner).depth, 0.0) << "corner " << corner << " of " << box;
        }
    }
}

TEST(Camera, EmptyBoundsLookAtOrigin)
{
    const Camera c = Camera::resolve(CameraSettings{}, BBoxd(), 32, 32);
    EXPECT_EQ(c.lookat(), Vec3d(0.0));
    EXPECT_TRUE(std::isfinite(c.eye()[2]));
    EXPECT_GT(c.eye()[2], 0.0);
}

/// The message of the InputError that resolve throws, or "" if it throws none.
std::string
refusal(const CameraSettings& s)
{
    try {
        Camera::resolve(s, kUnitBox, 16, 16);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(Camera, EyeOnLookatIsRefused)
{
    const std::string m = refusal(lookingFrom(Vec3d(1.0, 2.0, 3.0), Vec3d(1.0, 2.0, 3.0)));
    EXPECT_NE(m.find("--eye"), std::string::npos) << m;
    EXPECT_NE(m.find("--lookat"), std::string::npos) << m;
}

TEST(Camera, UpParallelToViewIsRefused)
{
    for (const Vec3d& up : {Vec3d(0.0, 0.0, 1.0), Vec3d(0.0, 0.0, -2.0), Vec3d(0.0)}) {
        CameraSettings s = lookingFrom(Vec3d(0.0, 0.0, 5.0), Vec3d(0.0));
        s.up = up;
        const std::string m = refusal(s);
        EXPECT_NE(m.find("--up"), std::string::npos) << "up " << up << ": '" << m << "'";
        // The automatic camera looks along -z: the same up is refused there too.
        CameraSettings automatic;
        automatic.up = up;
        EXPECT_NE(refusal(automatic).find("--up"), std::string::npos) << "up " << up;
    }
    // Nearly parallel is still a plane.
    CameraSettings s = lookingFrom(Vec3d(0.0, 0.0, 5.0), Vec3d(0.0));
    s.up = Vec3d(0.0, 1e-3, 1.0);
    EXPECT_EQ(refusal(s), "");
}


TEST(Camera, ExrAttributesMapEveryPixelsRayToItsNdcCentre)
{
    // Perspective and orthographic, off-axis, and an image wider than tall.
    CameraSettings persp = lookingFrom(Vec3d(3.0, -2.0, 7.0), Vec3d(0.2, 0.4, -0.3));
    persp.up = Vec3d(0.1, 1.0, 0.2);
    persp.fovDegrees = 55.0;
    CameraSettings ortho = persp;
    ortho.orthoWidth = 2.5;
    const int W = 37, H = 23;
    for (const CameraSettings& s : {persp, ortho}) {
        const Camera c = Camera::resolve(s, kUnitBox, W, H);
        const ImageCamera exr = c.exrCamera();
        const std::string what = c.orthographic() ? "orthographic" : "perspective";
        for (const auto [i, j] : {std::pair{0, 0}, std::pair{W - 1, 0}, std::pair{17, 9}, std::pair{3, H - 1}}) {
            const WorldRay r = c.ray(i, j);
            for (const double t : {0.5, 4.0, 30.0}) {
                const Vec3d p = r.origin + r.dir * t;
                const std::array<double, 4> ndc = test::timesRow(p, exr.worldToNDC);
                EXPECT_NEAR(ndc[0] / ndc[3], (i + 0.5) / W, kEdgeSlack) << what << " pixel " << i << "," << j;
                EXPECT_NEAR(ndc[1] / ndc[3], (j + 0.5) / H, kEdgeSlack) << what << " pixel " << i << "," << j;
                // Camera space: z is the distance along the view, x right, y up.
                const std::array<double, 4> cam = test::timesRow(p, exr.worldToCamera);
                const ScreenPoint sp = project(c, W, H, p);
                EXPECT_NEAR(cam[2], sp.depth, 1e-9) << what;
                EXPECT_EQ(cam[0] > 0.0, screenX(i, W) > 0.0) << what;
                EXPECT_EQ(cam[1] > 0.0, screenY(j, H) > 0.0) << what;
            }
        }
        const std::array<double, 4> eye = test::timesRow(c.eye(), exr.worldToCamera);
        EXPECT_NEAR(std::abs(eye[0]) + std::abs(eye[1]) + std::abs(eye[2]), 0.0, 1e-12) << what << ": the eye";
    }
    EXPECT_NEAR(Camera::resolve(persp, kUnitBox, W, H).exrCamera().screenWindowWidth,
                2.0 * std::tan(0.5 * 55.0 * M_PI / 180.0) * W / H, kTolerance);
    EXPECT_NEAR(Camera::resolve(ortho, kUnitBox, W, H).exrCamera().screenWindowWidth, 2.5, kTolerance);
}

} // namespace camera_test
} // namespace zeta
