/// @file motion_cli_test.cpp
/// @brief Motion blur through the real executable: the velocity found by Houdini's names (a
/// vec3 `vel` or `v`, or float `vel.x vel.y vel.z`) or named with --velocity, all giving one
/// image; a scene file's motion keys; every bad option or grid refused in one line, nothing written.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace zeta::test {
namespace motion_cli_test {

namespace fs = std::filesystem;

/// A box of density 1 and its velocity (world units per second) as a vec3 grid named @a name.
openvdb::GridPtrVec
movingBox(const std::string& name)
{
    initOpenVdb();
    auto density = voxelBox(openvdb::CoordBBox({0, 0, 0}, {15, 15, 15}), 1.0f);
    density->setName("density");
    auto v = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    v->tree().fill(openvdb::CoordBBox({-8, -8, -8}, {23, 23, 23}), openvdb::Vec3s(12.0f, 3.0f, 0.0f));
    v->setName(name);
    return {density, v};
}

/// The same velocity as three float grids NAME.x NAME.y NAME.z.
openvdb::GridPtrVec
movingBoxByComponents(const std::string& name)
{
    openvdb::GridPtrVec grids = movingBox("unused");
    const auto v = openvdb::gridPtrCast<openvdb::Vec3SGrid>(grids[1]);
    grids.pop_back();
    for (int a = 0; a < 3; ++a) {
        auto c = openvdb::FloatGrid::create(0.0f);
        c->tree().fill(openvdb::CoordBBox({-8, -8, -8}, {23, 23, 23}), v->tree().getValue(openvdb::Coord(0))[a]);
        c->setName(name + "." + "xyz"[a]);
        grids.push_back(c);
    }
    return grids;
}

class MotionCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        mRoot = scratchFolder();
        fs::create_directories(mRoot + "/in");
        fs::create_directories(mRoot + "/out");
    }
    std::string in(const std::string& name, const openvdb::GridPtrVec& grids) const
    {
        const std::string path = mRoot + "/in/" + name;
        writeVdb(path, grids);
        return path;
    }
    std::string out(const std::string& name) const { return mRoot + "/out/" + name; }
    RunResult render(const std::string& input, const std::string& output, const std::vector<std::string>& extra) const
    {
        std::vector<std::string> args{"render", input, "-o", output, "--res", "40x30", "--extinction", "0.2"};
        args.insert(args.end(), extra.begin(), extra.end());
        return runZeta(args);
    }
    void expectOutputEmpty() const { EXPECT_EQ(listFolder(mRoot + "/out"), std::vector<std::string>{}); }
    const std::string& root() const { return mRoot; }

private:
    std::string mRoot;
};

TEST_F(MotionCli, EveryFormOfTheVelocityGivesOneImage)
{
    const std::vector<std::string> blur{"--motion-blur", "--fps", "1", "--motion-samples", "8"};
    expectSuccess(render(in("vel.vdb", movingBox("vel")), out("vel.exr"), blur));
    expectSuccess(render(in("v.vdb", movingBox("v")), out("v.exr"), blur));
    expectSuccess(render(in("components.vdb", movingBoxByComponents("vel")), out("components.exr"), blur));
    std::vector<std::string> named = blur;
    named.insert(named.end(), {"--velocity", "flow"});
    expectSuccess(render(in("flow.vdb", movingBoxByComponents("flow")), out("flow.exr"), named));
    expectSuccess(render(in("still.vdb", movingBox("vel")), out("still.exr"), {}));
    const Image vel = readExr(out("vel.exr"));
    for (const char* other : {"v.exr", "components.exr", "flow.exr"}) {
        EXPECT_EQ(readExr(out(other)).rgba, vel.rgba) << other;
    }
    EXPECT_GT(compareImages(vel, readExr(out("still.exr"))).maxAbs, 0.05) << "the blur shows";
    EXPECT_NE(metadataValue(vel, "zeta:motionBlur").find("shutter -0.25,0.25 frames at 1 fps, 8 rays a pixel"),
              std::string::npos);
}

TEST_F(MotionCli, ASceneFileAsksForMotionBlurWithItsKeys)
{
    const std::string volume = in("flow.vdb", movingBoxByComponents("flow"));
    const std::string scene = root() + "/in/scene.json";
    std::ofstream(scene) << R"({"volume": {"file": "flow.vdb", "velocity": "flow"}, "medium": {"absorption": 0.2, "source": 1},
        "render": {"resolution": [40, 30], "motion_blur": true, "shutter": [-0.25, 0.25], "fps": 1,
                   "motion_samples": 8}, "outputs": [{"path": "../out/scene.exr"}]})";
    expectSuccess(runZeta({"render", scene}));
    expectSuccess(render(volume, out("cli.exr"), {"--motion-blur", "--fps", "1", "--motion-samples", "8", "--velocity", "flow"}));
    EXPECT_EQ(readExr(out("scene.exr")).rgba, readExr(out("cli.exr")).rgba);
}

TEST_F(MotionCli, BadMotionOptionsAndGridsAreRefusedAndWriteNothing)
{
    const std::string moving = in("vel.vdb", movingBox("vel"));
    const std::string still = in("still.vdb", {movingBox("vel")[0]});
    const std::string image = out("x.exr");
    const std::vector<std::tuple<std::string, std::vector<std::string>, std::string>> cases{
        {still, {"--motion-blur"}, "--motion-blur needs a velocity grid: a vec3 grid 'vel' or 'v'"},
        {moving, {"--motion-blur", "--velocity", "density"}, "density: a velocity grid must hold vec3 values, this one holds float"},
        {moving, {"--motion-blur", "--velocity", "wind"}, "no velocity grid 'wind'"},
        {moving, {"--shutter", "0,1"}, "--shutter, --fps, --velocity and --motion-samples shape motion blur: give --motion-blur"},
        {moving, {"--motion-blur", "--shutter", "1,0"}, "--shutter 1,0: must be OPEN,CLOSE with OPEN <= CLOSE (frames)"},
        {moving, {"--motion-blur", "--shutter", "1"}, "--shutter 1: must be two numbers OPEN,CLOSE (frames)"},
        {moving, {"--motion-blur", "--shutter", "nan,1"}, "--shutter 'nan,1'"},
        {moving, {"--motion-blur", "--fps", "0"}, "--fps 0: must be > 0"},
        {moving, {"--motion-blur", "--fps", "fast"}, "--fps 'fast'"},
        {moving, {"--motion-blur", "--motion-samples", "0"}, "--motion-samples '0': expected an integer from 1 to 4096"},
        {moving, {"--motion-blur", "--shadows", "map"}, "--motion-blur with --shadows map"},
        {moving, {"--motion-blur", "--aov", "depth"}, "--motion-blur with --aov depth"},
        {moving, {"--motion-blur", "--deep", out("d.exr")}, "--motion-blur with --deep"},
        {moving, {"--motion-blur", "--quadrature", "linear"}, "--quadrature linear: this rule is kept"},
        {moving, {"--velocity", ""}, "--velocity '': an empty value"},
    };
    for (const auto& [input, args, key] : cases) {
        SCOPED_TRACE(key);
        expectRefusal(render(input, image, args), key);
        expectOutputEmpty();
    }
    expectRefusal(runZeta({"render", moving, "--model", "vdb_render", "-o", image, "--motion-blur"}),
                  "--motion-blur is an option of zeta's own model, not of --model vdb_render");
    expectOutputEmpty();
}

TEST_F(MotionCli, ZetaCloudWritesAVelocityThatBlursItsRender)
{
    const std::string cloud = out("cloud.vdb");
    const RunResult made = runZeta({"cloud", "-o", cloud, "--radius", "24", "--frequency", "0.05", "--threshold", "0.2",
                                    "--drift", "6,0,0", "--swirl", "0.5"});
    expectSuccess(made);
    EXPECT_NE(made.out.find("and its velocity, grid vel ("), std::string::npos) << made;
    expectSuccess(render(cloud, out("still.exr"), {}));
    expectSuccess(render(cloud, out("blurred.exr"), {"--motion-blur", "--fps", "1", "--motion-samples", "4"}));
    EXPECT_GT(compareImages(readExr(out("still.exr")), readExr(out("blurred.exr"))).maxAbs, 0.05);
    for (const auto& [args, key] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"--drift", "1,2"}, "--drift '1,2'"}, {{"--swirl", "nan"}, "--swirl 'nan'"}, {{"--swirl", ""}, "--swirl ''"}}) {
        std::vector<std::string> full{"cloud", "-o", out("bad.vdb"), "--radius", "8"};
        full.insert(full.end(), args.begin(), args.end());
        expectRefusal(runZeta(full), key);
        EXPECT_FALSE(fs::exists(out("bad.vdb")));
    }
}

} // namespace motion_cli_test
} // namespace zeta::test
