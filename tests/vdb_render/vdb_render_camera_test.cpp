/// @file vdb_render_camera_test.cpp
/// @brief The EXR camera attributes of vdb_render's cameras (OpenVDB's PerspectiveCamera and
/// OrthographicCamera): every pixel's ray maps to its NDC centre.

#include "support/row_vector.h"
#include "vdb_render/vdb_render_camera.h"

#include <openvdb/tools/RayTracer.h>

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <utility>

namespace zeta {
namespace vdb_render_camera_test {

using openvdb::Vec3d;


TEST(VdbRenderCamera, ExrAttributesMapEveryPixelsRayToItsNdcCentre)
{
    constexpr int W = 41, H = 27;
    openvdb::tools::Film film(W, H);
    const Vec3d rotate(10.0, -25.0, 5.0), translate(3.0, -1.0, 40.0);
    std::unique_ptr<openvdb::tools::BaseCamera> cameras[2] = {
        std::make_unique<openvdb::tools::PerspectiveCamera>(film, rotate, translate, 50.0, 41.2136, 1e-3, 1e30),
        std::make_unique<openvdb::tools::OrthographicCamera>(film, rotate, translate, 7.5, 1e-3, 1e30)};
    for (int k = 0; k < 2; ++k) {
        const bool ortho = k == 1;
        const ImageCamera exr = exrCameraOf(*cameras[k], W, H, ortho);
        for (const auto [i, j] : {std::pair{0, 0}, std::pair{W - 1, 0}, std::pair{20, 13}, std::pair{5, H - 1}}) {
            const openvdb::math::Ray<double> ray = cameras[k]->getRay(std::size_t(i), std::size_t(j));
            for (const double t : {1.0, 25.0, 300.0}) {
                const std::array<double, 4> ndc = test::timesRow(ray.eye() + ray.dir() * t, exr.worldToNDC);
                EXPECT_NEAR(ndc[0] / ndc[3], (i + 0.5) / W, 1e-9) << (ortho ? "ortho" : "persp") << " " << i << "," << j;
                EXPECT_NEAR(ndc[1] / ndc[3], (j + 0.5) / H, 1e-9) << (ortho ? "ortho" : "persp") << " " << i << "," << j;
            }
        }
    }
}

} // namespace vdb_render_camera_test
} // namespace zeta
