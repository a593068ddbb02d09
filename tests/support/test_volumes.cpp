#include "support/test_volumes.h"

#include "vdb/grid_catalog.h"

#include <openvdb/io/File.h>
#include <openvdb/io/Stream.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace zeta::test {

void
initOpenVdb()
{
    initializeOpenVdb();
}

namespace {

openvdb::FloatGrid::Ptr
emptyFog(double voxel)
{
    initOpenVdb();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setName("density");
    return grid;
}

} // namespace

openvdb::FloatGrid::Ptr
tileBox(const openvdb::CoordBBox& box, float density, double voxel)
{
    auto grid = emptyFog(voxel);
    grid->tree().fill(box, density, /*active=*/true);
    return grid;
}

openvdb::FloatGrid::Ptr
voxelBox(const openvdb::CoordBBox& box, float density, double voxel)
{
    auto grid = emptyFog(voxel);
    auto acc = grid->getAccessor();
    for (auto it = box.begin(); it; ++it) acc.setValueOn(*it, density);
    return grid;
}

openvdb::FloatGrid::Ptr
fogSphere(float radius, const openvdb::Vec3f& centre, float voxel)
{
    initOpenVdb();
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(radius, centre, voxel, 3.0f);
    openvdb::tools::sdfToFogVolume(*grid);
    grid->setName("density");
    return grid;
}

openvdb::FloatGrid::Ptr
sparseIslands(unsigned seed, int count, int extent)
{
    auto grid = emptyFog(1.0);
    std::mt19937 rng(seed);
    auto acc = grid->getAccessor();
    for (int n = 0; n < count; ++n) {
        // One draw a statement: the order of a call's arguments is the compiler's (GCC's
        // right to left drew z first, clang's x), and the islands must not depend on it.
        const double z = rng() % extent, y = rng() % extent, x = rng() % extent;
        const openvdb::Vec3d c(x, y, z);
        const double R = 2.0 + rng() % 7;
        const float amplitude = 0.2f + float(rng() % 100) / 50.0f;
        const int r = int(std::ceil(R));
        for (int x = -r; x <= r; ++x)
            for (int y = -r; y <= r; ++y)
                for (int z = -r; z <= r; ++z) {
                    const double q = (x * x + y * y + z * z) / (R * R);
                    if (q >= 1.0) continue;
                    const openvdb::Coord ijk(int(c[0]) + x, int(c[1]) + y, int(c[2]) + z);
                    acc.setValueOn(ijk, acc.getValue(ijk) + amplitude * float(1.0 - q));
                }
    }
    return grid;
}

DensityVolume
volumeOf(openvdb::FloatGrid::Ptr grid, const std::string& label)
{
    return DensityVolume::fromGrid(grid, label, BadVoxelPolicy::Refuse);
}

EaSettings
smallSettings(int width, int height)
{
    EaSettings s;
    s.width = width;
    s.height = height;
    return s;
}

RenderJob
vdbRenderJob(int width, int height, const openvdb::Vec3d& translate)
{
    RenderJob job;
    job.model = Model::VdbRender;
    job.vdbRender.width = width;
    job.vdbRender.height = height;
    job.vdbRender.translate = translate;
    return job;
}

void
writeVdb(const std::string& path, const openvdb::GridPtrVec& grids)
{
    initOpenVdb();
    openvdb::io::File file(path);
    file.write(grids);
    file.close();
}

openvdb::GridPtrVec
readVdbIfThere(const std::string& path)
{
    initOpenVdb();
    if (!std::filesystem::exists(path)) return {};
    std::ifstream in(path, std::ios::binary);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    return *stream.getGrids();
}

std::string
scratchFolder()
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name) {
        if (c == '/') c = '_';
    }
    const auto dir = std::filesystem::temp_directory_path() / ("zeta-test-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

} // namespace zeta::test
