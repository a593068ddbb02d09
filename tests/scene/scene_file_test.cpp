/// scene_file.h: a full scene file parses to the struct it describes, omitted keys take the
/// structs' defaults, a number means grey, relative paths resolve against the scene file's
/// folder, and every bad document is refused with one line naming the file and JSON path.

#include "support/input_error.h"
#include "support/test_volumes.h"
#include "zeta/error.h"
#include "zeta/scene_file.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace zeta {
namespace scene_file_test {

using nlohmann::json;
using openvdb::Vec3d;
namespace fs = std::filesystem;

/// The folder the documents of parseError resolve against.
const fs::path kBase = "/base";

/// Writes @a text to @a dir / @a name (creating its folders) and returns the path.
std::string
writeFile(const fs::path& dir, const std::string& name, const std::string& text)
{
    const fs::path path = dir / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
}


/// The message parseScene gives for the document @a text, named "scene.json".
std::string
parseError(const std::string& text)
{
    return test::inputErrorOf([&] { parseScene(json::parse(text), kBase, "scene.json"); });
}

Scene
parse(const std::string& text)
{
    return parseScene(json::parse(text), kBase, "scene.json");
}

/// A document with a volume and the members @a rest (a comma-separated list, without braces).
std::string
withVolume(const std::string& rest)
{
    return R"({"volume": {"file": "a.vdb"}, )" + rest + "}";
}

TEST(SceneFile, FullExampleFillsEveryField)
{
    const fs::path dir = test::scratchFolder();
    const std::string path = writeFile(dir, "scene.json", R"({
      "volume": {"file": "smoke1.vdb", "density": "density[1]", "temperature": "heat", "color": "Cd",
                 "transform": [[2, 0, 0, 0], [0, 3, 0, 0], [0, 0, 4, 0], [5, 6, 7, 1]],
                 "from_level_set": true, "sanitize": true},
      "medium": {"absorption": [0.1, 0.2, 0.3], "scattering": [1, 2, 3], "density_scale": 2.5,
                 "source": [0.4, 0.5, 0.6], "emission_scale": 3, "emission_color": [1, 0.5, 0.25],
                 "blackbody": {"temperature_scale": 2000, "temperature_offset": 500, "intensity": 4,
                               "normalize": true},
                 "anisotropy": -0.5},
      "lights": [{"type": "directional", "direction": [-1, 1, 1], "color": [1, 0.9, 0.8], "intensity": 2},
                 {"type": "point", "position": [1, 2, 3], "color": [0.5, 0.5, 0.5], "intensity": 100}],
      "ambient": [0.01, 0.02, 0.03],
      "camera": {"eye": [0, 0, 100], "lookat": [1, 2, 3], "up": [0, 0, 1], "fov": 30},
      "render": {"resolution": [320, 200], "sampler": "nearest", "quadrature": "exact", "zeta": "exact",
                 "simd": "off", "table_size": 1024, "step": 0.25, "offset": 0.125, "jitter": true,
                 "seed": 18446744073709551615, "min_transmittance": 0.001, "background": [0.1, 0.2, 0.3],
                 "shadows": "cache", "shadow_step": 2, "dense": true, "threads": 3},
      "outputs": [{"path": "smoke.exr", "aovs": ["transmittance", "depth"], "half": true, "compression": "dwab"},
                  {"path": "/abs/smoke.PNG"}]
    })");
    const Scene s = loadSceneFile(path);

    EXPECT_EQ(s.volume.file, (dir / "smoke1.vdb").string());
    EXPECT_EQ(s.volume.density, "density[1]");
    EXPECT_FALSE(s.volume.emission.has_value());
    EXPECT_EQ(s.volume.temperature, "heat");
    EXPECT_EQ(s.volume.color, "Cd");
    ASSERT_TRUE(s.volume.transform.has_value());
    EXPECT_EQ(*s.volume.transform, openvdb::Mat4d(2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 5, 6, 7, 1));
    EXPECT_TRUE(s.volume.fromLevelSet);
    EXPECT_TRUE(s.volume.sanitize);

    EXPECT_EQ(s.medium.sigmaA, Vec3d(0.1, 0.2, 0.3));
    EXPECT_EQ(s.medium.sigmaS, Vec3d(1, 2, 3));
    EXPECT_EQ(s.medium.densityScale, 2.5);
    EXPECT_EQ(s.medium.source, Vec3d(0.4, 0.5, 0.6));
    EXPECT_EQ(s.medium.emissionScale, 3.0);
    EXPECT_EQ(s.medium.emissionColor, Vec3d(1, 0.5, 0.25));
    ASSERT_TRUE(s.medium.blackbody.has_value());
    EXPECT_EQ(s.medium.blackbody->temperatureScale, 2000.0);
    EXPECT_EQ(s.medium.blackbody->temperatureOffset, 500.0);
    EXPECT_EQ(s.medium.blackbody->intensity, 4.0);
    EXPECT_TRUE(s.medium.blackbody->normalize);
    EXPECT_EQ(s.medium.anisotropy, -0.5);
    EXPECT_FALSE(s.transferFunction.has_value());

    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, Light::Type::Directional);
    EXPECT_EQ(s.lights[0].direction, Vec3d(-1, 1, 1));
    EXPECT_EQ(s.lights[0].color, Vec3d(1, 0.9, 0.8));
    EXPECT_EQ(s.lights[0].intensity, 2.0);
    EXPECT_EQ(s.lights[1].type, Light::Type::Point);
    EXPECT_EQ(s.lights[1].position, Vec3d(1, 2, 3));
    EXPECT_EQ(s.lights[1].color, Vec3d(0.5));
    EXPECT_EQ(s.lights[1].intensity, 100.0);
    EXPECT_EQ(s.ambient, Vec3d(0.01, 0.02, 0.03));

    const RenderSettings& r = s.settings;
    EXPECT_EQ(r.camera.eye, Vec3d(0, 0, 100));
    EXPECT_EQ(r.camera.lookat, Vec3d(1, 2, 3));
    EXPECT_EQ(r.camera.up, Vec3d(0, 0, 1));
    EXPECT_EQ(r.camera.fovDegrees, 30.0);
    EXPECT_FALSE(r.camera.orthoWidth.has_value());
    EXPECT_EQ(r.width, 320);
    EXPECT_EQ(r.height, 200);
    EXPECT_EQ(r.sampler, SamplerKind::Nearest);
    EXPECT_EQ(r.quadrature, Quadrature::Exact);
    EXPECT_EQ(r.zeta, ZetaMode::Exact);
    EXPECT_EQ(r.simd, SimdMode::Off);
    EXPECT_EQ(r.tableSize, 1024);
    EXPECT_EQ(r.stepVoxels, 0.25);
    EXPECT_EQ(r.offset, 0.125);
    EXPECT_TRUE(r.jitter);
    EXPECT_EQ(r.seed, std::numeric_limits<std::uint64_t>::max());
    EXPECT_EQ(r.minTransmittance, 0.001);
    EXPECT_EQ(r.background, Vec3d(0.1, 0.2, 0.3));
    EXPECT_EQ(r.shadows, ShadowMode::Cache);
    EXPECT_EQ(r.shadowStepVoxels, 2.0);
    EXPECT_TRUE(r.dense);
    EXPECT_EQ(r.threads, 3);

    ASSERT_EQ(s.outputs.size(), 2u);
    EXPECT_EQ(s.outputs[0].path, (dir / "smoke.exr").string());
    EXPECT_EQ(s.outputs[0].aovs, (std::vector<std::string>{"transmittance", "depth"}));
    EXPECT_TRUE((s.outputs[0].exr == ExrFormat{true, ExrCompression::Dwab}));
    EXPECT_EQ(s.outputs[1].path, "/abs/smoke.PNG");
    EXPECT_TRUE(s.outputs[1].exr == ExrFormat{});
    EXPECT_TRUE(s.outputs[1].aovs.empty());
}

TEST(SceneFile, DeepOutputsSamplesAndClipPlanes)
{
    const Scene s = parse(withVolume(R"("camera": {"clip": [2, 7.5]}, "render": {"deep_samples": 12},
        "outputs": [{"path": "/abs/a.exr"}, {"path": "/abs/deep.exr", "deep": true, "aovs": ["emission"]}])"));
    EXPECT_EQ(s.settings.camera.clipNear, 2.0);
    EXPECT_EQ(s.settings.camera.clipFar, 7.5);
    EXPECT_EQ(s.settings.deepSamples, 12);
    ASSERT_EQ(s.outputs.size(), 2u);
    EXPECT_FALSE(s.outputs[0].deep);
    EXPECT_TRUE(s.outputs[1].deep);
    EXPECT_EQ(s.outputs[1].aovs, std::vector<std::string>{"emission"});
}

TEST(SceneFile, MotionBlurKeys)
{
    const Scene s = parse(R"({"volume": {"file": "a.vdb", "velocity": "flow"},
        "render": {"motion_blur": true, "shutter": [-0.5, 0], "fps": 30, "motion_samples": 7}})");
    EXPECT_EQ(s.volume.velocity, std::optional<std::string>("flow"));
    EXPECT_TRUE(s.settings.motion.enabled);
    EXPECT_EQ(s.settings.motion.open, -0.5);
    EXPECT_EQ(s.settings.motion.close, 0.0);
    EXPECT_EQ(s.settings.motion.fps, 30.0);
    EXPECT_EQ(s.settings.motion.samples, 7);
}

TEST(SceneFile, OrthographicCamera)
{
    const Scene s = parse(withVolume(R"("camera": {"ortho": 12.5})"));
    EXPECT_EQ(s.settings.camera.orthoWidth, 12.5);
    EXPECT_EQ(s.settings.camera.fovDegrees, CameraSettings{}.fovDegrees);
}

TEST(SceneFile, InlineTransferFunction)
{
    const Scene s = parse(withVolume(R"("transfer_function": {
        "color": [[0, 0, 0, 1], [0.5, 1, 1, 1], [1, 1, 0.5, 0]],
        "extinction": [[0, 0], [1, 4]]})"));
    ASSERT_TRUE(s.transferFunction.has_value());
    const TransferFunction& tf = *s.transferFunction;
    ASSERT_EQ(tf.color.size(), 3u);
    EXPECT_EQ(tf.color[0], std::make_pair(0.0, Vec3d(0, 0, 1)));
    EXPECT_EQ(tf.color[1], std::make_pair(0.5, Vec3d(1, 1, 1)));
    EXPECT_EQ(tf.color[2], std::make_pair(1.0, Vec3d(1, 0.5, 0)));
    EXPECT_EQ(tf.extinction, (std::vector<std::pair<double, double>>{{0, 0}, {1, 4}}));
}

TEST(SceneFile, ParaViewTransferFunction)
{
    const fs::path dir = test::scratchFolder();
    // Two maps; "name" picks the second. Display colours 0 and 1 decode to linear 0 and 1.
    writeFile(dir, "maps/cool.json", R"([
        {"Name": "Other", "RGBPoints": [0, 1, 0, 0, 1, 0, 1, 0]},
        {"Name": "Test", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Points": [0, 0, 0.5, 0, 1, 0.5, 0.5, 0]}])");
    writeFile(dir, "maps/no_opacity.json", R"([{"Name": "Plain", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]}])");

    const auto scene = [&](const std::string& tf) {
        return loadSceneFile(writeFile(dir, "scene.json", withVolume(R"("transfer_function": )" + tf)));
    };
    const Scene scaled = scene(R"({"paraview": "maps/cool.json", "name": "Test", "extinction_scale": 4})");
    EXPECT_EQ(scaled.transferFunction->color,
              (std::vector<std::pair<double, Vec3d>>{{0, Vec3d(0)}, {1, Vec3d(1)}}));
    EXPECT_EQ(scaled.transferFunction->extinction, (std::vector<std::pair<double, double>>{{0, 0}, {1, 2}}));

    const Scene overridden = scene(R"({"paraview": "maps/cool.json", "name": "Test", "extinction": [[0, 7]]})");
    EXPECT_EQ(overridden.transferFunction->extinction, (std::vector<std::pair<double, double>>{{0, 7}}));

    const Scene plain = scene(R"({"paraview": "maps/no_opacity.json", "extinction": [[0, 1], [1, 3]]})");
    EXPECT_EQ(plain.transferFunction->extinction, (std::vector<std::pair<double, double>>{{0, 1}, {1, 3}}));

    const std::string file = (dir / "scene.json").string();
    EXPECT_EQ(test::inputErrorOf([&] { scene(R"({"paraview": "maps/no_opacity.json"})"); }),
              file + ": transfer_function.extinction: required: the ParaView map has no opacity \"Points\"");
    // The colour map's own errors name it, after the key that led there.
    const std::string missing = test::inputErrorOf([&] { scene(R"({"paraview": "maps/missing.json"})"); });
    EXPECT_EQ(missing.rfind(file + ": transfer_function.paraview: " + (dir / "maps/missing.json").string() + ": ", 0),
              0u)
        << missing;
}

TEST(SceneFile, OmittedKeysTakeTheStructDefaults)
{
    const Scene s = parse(R"({"volume": {"file": "a.vdb"}})");
    const Scene d;
    EXPECT_EQ(s.volume.file, (kBase / "a.vdb").string());
    EXPECT_EQ(s.volume.density, "");
    EXPECT_FALSE(s.volume.emission || s.volume.temperature || s.volume.transform);
    EXPECT_FALSE(s.volume.fromLevelSet || s.volume.sanitize);

    // A scene file's medium absorbs with sigma_a = 1 and has no constant source.
    EXPECT_EQ(s.medium.sigmaA, Vec3d(1.0));
    EXPECT_EQ(s.medium.source, Vec3d(0.0));
    EXPECT_EQ(s.medium.sigmaS, d.medium.sigmaS);
    EXPECT_EQ(s.medium.densityScale, d.medium.densityScale);
    EXPECT_EQ(s.medium.emissionScale, d.medium.emissionScale);
    EXPECT_EQ(s.medium.emissionColor, d.medium.emissionColor);
    EXPECT_FALSE(s.medium.blackbody.has_value());
    EXPECT_EQ(s.medium.anisotropy, d.medium.anisotropy);
    EXPECT_FALSE(s.transferFunction.has_value());
    EXPECT_TRUE(s.lights.empty());
    EXPECT_EQ(s.ambient, Vec3d(0.0));
    EXPECT_TRUE(s.outputs.empty());

    const RenderSettings& r = s.settings;
    const RenderSettings& rd = d.settings;
    EXPECT_FALSE(r.camera.eye || r.camera.lookat || r.camera.orthoWidth);
    EXPECT_EQ(r.camera.up, rd.camera.up);
    EXPECT_EQ(r.camera.fovDegrees, rd.camera.fovDegrees);
    EXPECT_EQ(r.width, rd.width);
    EXPECT_EQ(r.height, rd.height);
    EXPECT_EQ(r.sampler, rd.sampler);
    EXPECT_EQ(r.quadrature, rd.quadrature);
    EXPECT_EQ(r.zeta, rd.zeta);
    EXPECT_EQ(r.tableSize, rd.tableSize);
    EXPECT_EQ(r.stepVoxels, rd.stepVoxels);
    EXPECT_EQ(r.offset, rd.offset);
    EXPECT_EQ(r.jitter, rd.jitter);
    EXPECT_EQ(r.seed, rd.seed);
    EXPECT_EQ(r.minTransmittance, rd.minTransmittance);
    EXPECT_EQ(r.background, rd.background);
    EXPECT_EQ(r.shadows, rd.shadows);
    EXPECT_EQ(r.shadowStepVoxels, rd.shadowStepVoxels);
    EXPECT_EQ(r.dense, rd.dense);
    EXPECT_EQ(r.threads, rd.threads);

    // A light's omitted keys, and an empty blackbody object, take the defaults too.
    const Scene lit = parse(R"({"volume": {"file": "a.vdb", "temperature": "heat"},
                                "medium": {"blackbody": {}}, "lights": [{}]})");
    ASSERT_EQ(lit.lights.size(), 1u);
    const Light dl;
    EXPECT_EQ(lit.lights[0].type, dl.type);
    EXPECT_EQ(lit.lights[0].direction, dl.direction);
    EXPECT_EQ(lit.lights[0].color, dl.color);
    EXPECT_EQ(lit.lights[0].intensity, dl.intensity);
    const BlackbodyMapping db;
    ASSERT_TRUE(lit.medium.blackbody.has_value());
    EXPECT_EQ(lit.medium.blackbody->temperatureScale, db.temperatureScale);
    EXPECT_EQ(lit.medium.blackbody->temperatureOffset, db.temperatureOffset);
    EXPECT_EQ(lit.medium.blackbody->intensity, db.intensity);
    EXPECT_EQ(lit.medium.blackbody->normalize, db.normalize);
}

TEST(SceneFile, NumberMeansGrey)
{
    const Scene s = parse(R"({"volume": {"file": "a.vdb"},
        "medium": {"absorption": 0.2, "scattering": 2, "source": 0.5, "emission_color": 0.75},
        "lights": [{"color": 0.25}], "ambient": 0.05, "render": {"background": 1}})");
    EXPECT_EQ(s.medium.sigmaA, Vec3d(0.2));
    EXPECT_EQ(s.medium.sigmaS, Vec3d(2.0));
    EXPECT_EQ(s.medium.source, Vec3d(0.5));
    EXPECT_EQ(s.medium.emissionColor, Vec3d(0.75));
    EXPECT_EQ(s.lights[0].color, Vec3d(0.25));
    EXPECT_EQ(s.ambient, Vec3d(0.05));
    EXPECT_EQ(s.settings.background, Vec3d(1.0));
}

TEST(SceneFile, RelativePathsResolveAgainstTheSceneFolder)
{
    const fs::path dir = test::scratchFolder();
    const std::string path = writeFile(dir, "scenes/lit.json", R"({
        "volume": {"file": "../volumes/a.vdb"},
        "outputs": [{"path": "images/lit.exr"}, {"path": "/tmp/lit.png"}]})");
    const Scene s = loadSceneFile(path);
    EXPECT_EQ(s.volume.file, (dir / "scenes" / "../volumes/a.vdb").string());
    EXPECT_EQ(s.outputs[0].path, (dir / "scenes" / "images/lit.exr").string());
    EXPECT_EQ(s.outputs[1].path, "/tmp/lit.png");

    // parseScene takes the folder it is given; an absolute volume path stays as it is.
    EXPECT_EQ(parseScene(json::parse(R"({"volume": {"file": "/data/a.vdb"}})"), "/other", "x.json").volume.file,
              "/data/a.vdb");
    EXPECT_EQ(parseScene(json::parse(R"({"volume": {"file": "a.vdb"}})"), "", "x.json").volume.file, "a.vdb");
}

TEST(SceneFile, ExampleScenesAreValid)
{
    int scenes = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(ZETA_REPO_ASSETS) / "scenes")) {
        const fs::path& path = entry.path();
        SCOPED_TRACE(path.string());
        ++scenes;
        const Scene s = loadSceneFile(path.string());
        EXPECT_FALSE(s.outputs.empty());
        EXPECT_TRUE(fs::exists(s.volume.file)) << s.volume.file;
    }
    EXPECT_GE(scenes, 6);
}

TEST(SceneFile, SyntaxErrorsGiveLineAndColumn)
{
    const fs::path dir = test::scratchFolder();
    const std::string path = writeFile(dir, "scene.json", "{\n  \"volume\": {\"file\": \"a.vdb\"},\n"
                                                          "  \"render\": {\"step\": }\n}\n");
    EXPECT_EQ(test::inputErrorOf([&] { loadSceneFile(path); }),
              path + ": line 3, column 22: syntax error while parsing value - unexpected '}'; expected '[', '{', or "
                     "a literal");

    const std::string empty = writeFile(dir, "empty.json", "");
    EXPECT_EQ(test::inputErrorOf([&] { loadSceneFile(empty); }),
              empty + ": line 1, column 1: syntax error while parsing value - unexpected end of input; expected '[', "
                      "'{', or a literal");

    const std::string huge = writeFile(dir, "huge.json", R"({"volume": {"file": "a.vdb"}, "render": {"step": 1e400}})");
    EXPECT_EQ(test::inputErrorOf([&] { loadSceneFile(huge); }), huge + ": number overflow parsing '1e400'");

    const std::string missing = (dir / "missing.json").string();
    EXPECT_EQ(test::inputErrorOf([&] { loadSceneFile(missing); }), missing + ": no such scene file");
}

TEST(SceneFile, DuplicateKeysAreErrors)
{
    const fs::path dir = test::scratchFolder();
    const auto load = [&](const std::string& text) {
        return test::inputErrorOf([&] { loadSceneFile(writeFile(dir, "scene.json", text)); });
    };
    const std::string file = (dir / "scene.json").string();
    EXPECT_EQ(load(R"({"volume": {"file": "a.vdb"}, "camera": {"fov": 40, "fov": 50}})"),
              file + ": camera.fov: duplicate key");
    EXPECT_EQ(load(R"({"volume": {"file": "a.vdb"}, "lights": [{}, {"type": "point", "type": "point"}]})"),
              file + ": lights[1].type: duplicate key");
    EXPECT_EQ(load(R"({"outputs": [[1, 2], {"path": "a.exr"}], "volume": {"file": "a.vdb"}, "volume": {}})"),
              file + ": volume: duplicate key");
    // The same key in two different objects is fine.
    EXPECT_EQ(load(R"({"volume": {"file": "a.vdb"}, "outputs": [{"path": "a.exr"}, {"path": "b.exr"}]})"),
              "");
}

TEST(SceneFile, NonFiniteNumbersInABuiltDocument)
{
    json doc = json::parse(R"({"volume": {"file": "a.vdb"}})");
    doc["render"]["step"] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(test::inputErrorOf([&] { parseScene(doc, kBase, "built"); }), "built: render.step: expected a finite number");
    // Integers a program puts in a document are signed; a seed may still be one.
    doc = json{{"volume", {{"file", "a.vdb"}}}, {"render", {{"seed", 7}, {"threads", 2}}}};
    EXPECT_EQ(parseScene(doc, kBase, "built").settings.seed, 7u);
}

struct BadDocument {
    std::string doc;
    std::string message;
};

TEST(SceneFile, BadDocumentsNameFileAndPath)
{
    std::string manyLights = R"("lights": [{})";
    for (int i = 1; i < 65; ++i) manyLights += ", {}";
    manyLights += "]";
    const std::string aovNames = "(known: transmittance, emission, scatter, depth, samples, variance)";

    const std::vector<BadDocument> cases = {
        // The document and its sections.
        {"[]", "scene.json: expected an object, got an array of 0"},
        {"{}", "scene.json: volume: required"},
        {withVolume(R"("colour": 1)"), "scene.json: colour: unknown key (known: volume, medium, transfer_function, "
                                       "lights, ambient, camera, render, outputs)"},
        {withVolume(R"("medium": [])"), "scene.json: medium: expected an object, got an array of 0"},
        // volume
        {R"({"volume": {}})", "scene.json: volume.file: required"},
        {R"({"volume": {"file": ""}})", R"(scene.json: volume.file: expected a non-empty string, got "")"},
        {R"({"volume": {"file": 3}})", "scene.json: volume.file: expected a non-empty string, got 3"},
        {R"({"volume": {"file": "a.vdb", "grid": "d"}})",
         "scene.json: volume.grid: unknown key (known: file, density, emission, temperature, color, velocity, transform, "
         "from_level_set, sanitize)"},
        {R"({"volume": {"file": "a.vdb", "from_level_set": 1}})",
         "scene.json: volume.from_level_set: expected true or false, got 1"},
        {R"({"volume": {"file": "a.vdb", "sanitize": "yes"}})",
         R"(scene.json: volume.sanitize: expected true or false, got "yes")"},
        {R"({"volume": {"file": "a.vdb", "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}})",
         "scene.json: volume.transform: expected 4 rows of 4 numbers, got an array of 3"},
        {R"({"volume": {"file": "a.vdb", "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1], [0, 0, 0, 1]]}})",
         "scene.json: volume.transform[2]: expected 4 numbers, got an array of 3"},
        {R"({"volume": {"file": "a.vdb", "transform": [[1, 0, 0, 0], [0, "1", 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})",
         R"(scene.json: volume.transform[1][1]: expected a number, got "1")"},
        {R"({"volume": {"file": "a.vdb", "transform": [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})",
         "scene.json: volume.transform: not affine: the last column must be 0, 0, 0, 1 (the translation goes in "
         "the last row)"},
        {R"({"volume": {"file": "a.vdb", "transform": [[1, 2, 3, 0], [2, 4, 6, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})",
         "scene.json: volume.transform: not invertible"},
        {R"({"volume": {"file": "a.vdb", "temperature": "heat"}})",
         "scene.json: volume.temperature: needs medium.blackbody, the mapping of its values to kelvin"},
        {R"({"volume": {"file": "a.vdb", "temperature": "heat", "emission": "flames"}, "medium": {"blackbody": {}}})",
         "scene.json: volume.temperature: and volume.emission: bind one emitting grid, not both"},
        // medium
        {withVolume(R"("medium": {"anisotropy": 1.5})"), "scene.json: medium.anisotropy: 1.5 is out of range (-1, 1)"},
        {withVolume(R"("medium": {"anisotropy": -1})"), "scene.json: medium.anisotropy: -1 is out of range (-1, 1)"},
        {withVolume(R"("medium": {"absorption": -0.5})"),
         "scene.json: medium.absorption: -0.5 is out of range [0, inf)"},
        {withVolume(R"("medium": {"scattering": [1, -2, 3]})"),
         "scene.json: medium.scattering[1]: -2 is out of range [0, inf)"},
        {withVolume(R"("medium": {"scattering": [1, 2]})"),
         "scene.json: medium.scattering: expected 3 numbers, got an array of 2"},
        {withVolume(R"("medium": {"source": "red"})"),
         R"(scene.json: medium.source: expected a number or 3 numbers, got "red")"},
        {withVolume(R"("medium": {"density_scale": -1})"),
         "scene.json: medium.density_scale: -1 is out of range [0, inf)"},
        {withVolume(R"("medium": {"emission_scale": "2"})"),
         R"(scene.json: medium.emission_scale: expected a number, got "2")"},
        {withVolume(R"("medium": {"blackbody": {}})"),
         "scene.json: medium.blackbody: needs volume.temperature, the grid it maps to kelvin"},
        {withVolume(R"("medium": {"blackbody": {"kelvin": 1}})"),
         "scene.json: medium.blackbody.kelvin: unknown key (known: temperature_scale, temperature_offset, "
         "intensity, normalize)"},
        {withVolume(R"("medium": {"blackbody": {"normalize": "true"}})"),
         R"(scene.json: medium.blackbody.normalize: expected true or false, got "true")"},
        {withVolume(R"("medium": {"blackbody": {"temperature_scale": -1}})"),
         "scene.json: medium.blackbody.temperature_scale: -1 is out of range [0, inf)"},
        // lights and ambient
        {withVolume(R"("lights": {})"), "scene.json: lights: expected an array of lights, got an object"},
        {withVolume(R"("lights": [{}, {"color": [1, 1]}])"),
         "scene.json: lights[1].color: expected 3 numbers, got an array of 2"},
        {withVolume(R"("lights": [{"type": "spot"}])"),
         R"(scene.json: lights[0].type: expected one of "directional", "point", got "spot")"},
        {withVolume(R"("lights": [{"direction": [0, 0, 0]}])"),
         "scene.json: lights[0].direction: expected a non-zero vector, got [0,0,0]"},
        {withVolume(R"("lights": [{"type": "point", "direction": [0, 1, 0]}])"),
         "scene.json: lights[0].direction: unknown key (known: type, position, color, intensity)"},
        {withVolume(R"("lights": [{"position": [0, 1, 0]}])"),
         "scene.json: lights[0].position: unknown key (known: type, direction, color, intensity)"},
        {withVolume(R"("lights": [{"intensity": -1}])"),
         "scene.json: lights[0].intensity: -1 is out of range [0, inf)"},
        {withVolume(manyLights), "scene.json: lights: 65 lights; at most 64"},
        {withVolume(R"("ambient": -1)"), "scene.json: ambient: -1 is out of range [0, inf)"},
        // camera
        {withVolume(R"("camera": {"fovv": 40})"),
         "scene.json: camera.fovv: unknown key (known: eye, lookat, up, fov, ortho, clip)"},
        {withVolume(R"("camera": {"clip": [5]})"),
         "scene.json: camera.clip: expected 2 numbers [near, far], distances along the view axis, got an array of 1"},
        {withVolume(R"("camera": {"clip": [5, 2]})"),
         "scene.json: camera.clip[1]: the far plane must lie beyond the near one"},
        {withVolume(R"("camera": {"clip": [-1, 2]})"), "scene.json: camera.clip[0]: -1 is out of range [0, inf)"},
        {withVolume(R"("camera": {"clip": [0, 0]})"), "scene.json: camera.clip[1]: 0 is out of range (0, inf)"},
        {withVolume(R"("camera": {"fov": 180})"), "scene.json: camera.fov: 180 is out of range (0, 180)"},
        {withVolume(R"("camera": {"fov": 0})"), "scene.json: camera.fov: 0 is out of range (0, 180)"},
        {withVolume(R"("camera": {"ortho": 0})"), "scene.json: camera.ortho: 0 is out of range (0, inf)"},
        {withVolume(R"("camera": {"fov": 30, "ortho": 10})"),
         "scene.json: camera.ortho: an orthographic camera has no field of view: remove camera.fov"},
        {withVolume(R"("camera": {"up": [0, 0, 0]})"),
         "scene.json: camera.up: expected a non-zero vector, got [0,0,0]"},
        {withVolume(R"("camera": {"eye": "0,0,1"})"), R"(scene.json: camera.eye: expected 3 numbers, got "0,0,1")"},
        // render
        {withVolume(R"("render": {"step": "fast"})"), R"(scene.json: render.step: expected a number, got "fast")"},
        {withVolume(R"("render": {"step": 0})"), "scene.json: render.step: 0 is out of range (0, inf)"},
        {withVolume(R"("render": {"shadow_step": -1})"), "scene.json: render.shadow_step: -1 is out of range (0, inf)"},
        {withVolume(R"("render": {"resolution": [640.0, 480]})"),
         "scene.json: render.resolution[0]: expected an integer, got 640.0"},
        {withVolume(R"("render": {"resolution": [0, 480]})"),
         "scene.json: render.resolution[0]: 0 is out of range [1, 65536]"},
        {withVolume(R"("render": {"resolution": [640, 65537]})"),
         "scene.json: render.resolution[1]: 65537 is out of range [1, 65536]"},
        {withVolume(R"("render": {"resolution": "640x480"})"),
         R"(scene.json: render.resolution: expected 2 integers [width, height], got "640x480")"},
        {withVolume(R"("render": {"table_size": 16777217})"),
         "scene.json: render.table_size: 16777217 is out of range [1, 16777216]"},
        {withVolume(R"("render": {"table_size": 18446744073709551615})"),
         "scene.json: render.table_size: 18446744073709551615 is out of range [1, 16777216]"},
        {withVolume(R"("render": {"offset": 1})"), "scene.json: render.offset: 1 is out of range [0, 1)"},
        {withVolume(R"("render": {"min_transmittance": 1})"),
         "scene.json: render.min_transmittance: 1 is out of range [0, 1)"},
        {withVolume(R"("render": {"threads": 4097})"), "scene.json: render.threads: 4097 is out of range [0, 4096]"},
        {withVolume(R"("render": {"threads": -1})"), "scene.json: render.threads: -1 is out of range [0, 4096]"},
        {withVolume(R"("render": {"motion_blur": 1})"), "scene.json: render.motion_blur: expected true or false, got 1"},
        {withVolume(R"("render": {"shutter": [0.5, -0.5]})"),
         "scene.json: render.shutter[1]: the shutter closes before it opens"},
        {withVolume(R"("render": {"shutter": 0.5})"),
         "scene.json: render.shutter: expected 2 numbers [open, close], frames relative to the frame, got 0.5"},
        {withVolume(R"("render": {"fps": 0})"), "scene.json: render.fps: 0 is out of range (0, inf)"},
        {withVolume(R"("render": {"motion_samples": 0})"),
         "scene.json: render.motion_samples: 0 is out of range [1, 4096]"},
        {R"({"volume": {"file": "a.vdb", "velocity": 3}})", "scene.json: volume.velocity: expected a non-empty string, got 3"},
        {withVolume(R"("render": {"deep_samples": 0})"),
         "scene.json: render.deep_samples: 0 is out of range [1, 4096]"},
        {withVolume(R"("render": {"deep_samples": 8.5})"),
         "scene.json: render.deep_samples: expected an integer, got 8.5"},
        {withVolume(R"("render": {"seed": -1})"), "scene.json: render.seed: expected a non-negative integer, got -1"},
        {withVolume(R"("render": {"seed": 1.5})"),
         "scene.json: render.seed: expected a non-negative integer, got 1.5"},
        {withVolume(R"("render": {"jitter": 0})"), "scene.json: render.jitter: expected true or false, got 0"},
        {withVolume(R"("render": {"sampler": "cubic"})"),
         R"(scene.json: render.sampler: expected one of "trilinear", "nearest", got "cubic")"},
        {withVolume(R"("render": {"quadrature": "simpson"})"),
         R"(scene.json: render.quadrature: expected one of "riemann", "max", "linear", "exact", got "simpson")"},
        {withVolume(R"("render": {"quadrature": "exact"})"),
         R"(scene.json: render.quadrature: "exact" integrates piecewise-constant voxels: it needs render.sampler )"
         R"("nearest")"},
        {withVolume(R"("render": {"zeta": "fast"})"),
         R"(scene.json: render.zeta: expected one of "table", "exact", got "fast")"},
        {withVolume(R"("render": {"simd": "neon"})"),
         R"(scene.json: render.simd: expected one of "auto", "off", "avx2", "avx512", got "neon")"},
        {withVolume(R"("render": {"simd": 2})"),
         R"(scene.json: render.simd: expected one of "auto", "off", "avx2", "avx512", got 2)"},
        {withVolume(R"("render": {"shadows": "soft"})"),
         R"(scene.json: render.shadows: expected one of "exact", "cache", "map", got "soft")"},
        {withVolume(R"("render": {"background": [0, 0, -1]})"),
         "scene.json: render.background[2]: -1 is out of range [0, inf)"},
        // outputs
        {withVolume(R"("outputs": {"path": "a.exr"})"),
         "scene.json: outputs: expected an array of outputs, got an object"},
        {withVolume(R"("outputs": [{"aovs": []}])"), "scene.json: outputs[0].path: required"},
        {withVolume(R"("outputs": [{"path": "a.exr", "format": "exr"}])"),
         "scene.json: outputs[0].format: unknown key (known: path, aovs, half, compression, deep)"},
        {withVolume(R"("outputs": [{"path": "a.exr", "deep": 1}])"),
         "scene.json: outputs[0].deep: expected true or false, got 1"},
        {withVolume(R"("outputs": [{"path": "a.png", "deep": true}])"),
         "scene.json: outputs[0].deep: a deep image is an .exr"},
        {withVolume(R"("outputs": [{"path": "a.exr", "deep": true, "half": true}])"),
         "scene.json: outputs[0].half: deep samples stay float (their Z and ZBack need it)"},
        {withVolume(R"("outputs": [{"path": "a.exr", "deep": true, "compression": "piz"}])"),
         R"(scene.json: outputs[0].compression: a deep EXR takes "none" or "zips" (OpenEXR codes deep data with no other))"},
        {withVolume(R"("outputs": [{"path": "a.exr", "compression": "lzw"}])"),
         R"(scene.json: outputs[0].compression: expected one of "zip", "none", "zips", "piz", "dwaa", "dwab", got "lzw")"},
        {withVolume(R"("outputs": [{"path": "a.exr", "half": 1}])"),
         "scene.json: outputs[0].half: expected true or false, got 1"},
        {withVolume(R"("outputs": [{"path": "a.png", "half": true}])"),
         "scene.json: outputs[0].half: a PNG has no EXR format; give it to an .exr output"},
        {withVolume(R"("outputs": [{"path": "a.png", "compression": "zip"}])"),
         "scene.json: outputs[0].compression: a PNG has no EXR format; give it to an .exr output"},
        {withVolume(R"("outputs": [{"path": "a.tiff"}])"),
         R"(scene.json: outputs[0].path: expected a .exr or .png file, got "a.tiff")"},
        {withVolume(R"("outputs": [{"path": "a.png", "aovs": ["depth"]}])"),
         "scene.json: outputs[0].aovs: a PNG holds RGBA only; AOVs need an .exr output"},
        {withVolume(R"("outputs": [{"path": "a.exr", "aovs": ["alpha"]}])"),
         R"(scene.json: outputs[0].aovs[0]: unknown AOV "alpha" )" + aovNames},
        {withVolume(R"("outputs": [{"path": "a.exr", "aovs": ["depth", "depth"]}])"),
         R"(scene.json: outputs[0].aovs[1]: "depth" is listed twice)"},
        {withVolume(R"("outputs": [{"path": "a.exr"}, {"path": "./a.exr"}])"),
         "scene.json: outputs[1].path: the same file as outputs[0].path"},
        // transfer_function
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "extinction": [[0, 1]]}, "lights": [{}])"),
         "scene.json: transfer_function: a transfer-function scene is emission-absorption; remove lights and ambient"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "extinction": [[0, 1]]}, "ambient": 0.1)"),
         "scene.json: transfer_function: a transfer-function scene is emission-absorption; remove lights and ambient"},
        {withVolume(R"("transfer_function": {"extinction": [[0, 1]]})"),
         R"(scene.json: transfer_function: expected exactly one of "color" (inline points) and "paraview" )"
         R"((a colour-map file))"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "paraview": "cool.json"})"),
         R"(scene.json: transfer_function: expected exactly one of "color" (inline points) and "paraview" )"
         R"((a colour-map file))"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]]})"),
         "scene.json: transfer_function.extinction: required"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1]], "extinction": [[0, 1]]})"),
         "scene.json: transfer_function.color[0]: expected [value, r, g, b], got an array of 3"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, -1, 1]], "extinction": [[0, 1]]})"),
         "scene.json: transfer_function.color[0][2]: -1 is out of range [0, inf)"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "extinction": 1})"),
         "scene.json: transfer_function.extinction: expected an array of [value, sigma], got 1"},
        {withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "extinction": [[0, 1]], "name": "Cool"})"),
         "scene.json: transfer_function.name: only with transfer_function.paraview"},
        {withVolume(R"("transfer_function": {"paraview": "cool.json", "extinction_scale": 2, "extinction": [[0, 1]]})"),
         "scene.json: transfer_function.extinction_scale: scales the map's opacity, which "
         "transfer_function.extinction replaces"},
    };
    ASSERT_GE(cases.size(), 30u);
    for (const BadDocument& c : cases) {
        SCOPED_TRACE(c.doc);
        EXPECT_EQ(parseError(c.doc), c.message);
    }
}

TEST(SceneFile, TransferFunctionValidationNamesThePath)
{
    // TransferFunction::validate words these; the scene file gives the prefix.
    const std::string unordered =
        parseError(withVolume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "extinction": [[1, 0], [0, 1]]})"));
    EXPECT_EQ(unordered.rfind("scene.json: transfer_function.extinction[1]: ", 0), 0u) << unordered;
    EXPECT_NE(unordered.find("increasing"), std::string::npos) << unordered;

    const std::string empty = parseError(withVolume(R"("transfer_function": {"color": [], "extinction": [[0, 1]]})"));
    EXPECT_EQ(empty.rfind("scene.json: transfer_function.color: ", 0), 0u) << empty;
}

} // namespace scene_file_test
} // namespace zeta
