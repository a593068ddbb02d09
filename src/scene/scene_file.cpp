#include "zeta/scene_file.h"

#include "scene/json_reader.h"
#include "zeta/error.h"
#include "zeta/limits.h"
#include "zeta/options.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

namespace zeta {

namespace {

using nlohmann::json;
using namespace scene_json;
namespace fs = std::filesystem;

/// @a text as a path; a relative one is taken from @a baseDir.
std::string
resolve(const fs::path& baseDir, const std::string& text)
{
    return (baseDir / text).string();
}

VolumeBinding
parseVolume(const Node& n, const fs::path& baseDir)
{
    n.requireObject({"file", "density", "emission", "temperature", "color", "velocity", "transform", "from_level_set",
                     "sanitize"});
    VolumeBinding v;
    v.file = resolve(baseDir, readString(n.require("file")));
    if (const auto f = n.get("density")) v.density = readString(*f);
    if (const auto f = n.get("emission")) v.emission = readString(*f);
    if (const auto f = n.get("temperature")) v.temperature = readString(*f);
    if (const auto f = n.get("color")) v.color = readString(*f);
    if (const auto f = n.get("velocity")) v.velocity = readString(*f);
    if (const auto f = n.get("transform")) v.transform = readTransform(*f);
    if (const auto f = n.get("from_level_set")) v.fromLevelSet = readBool(*f);
    if (const auto f = n.get("sanitize")) v.sanitize = readBool(*f);
    return v;
}

BlackbodyMapping
parseBlackbody(const Node& n)
{
    n.requireObject({"temperature_scale", "temperature_offset", "intensity", "normalize"});
    BlackbodyMapping b;
    if (const auto f = n.get("temperature_scale")) b.temperatureScale = readNumber(*f, kNonNegative);
    if (const auto f = n.get("temperature_offset")) b.temperatureOffset = readNumber(*f);
    if (const auto f = n.get("intensity")) b.intensity = readNumber(*f, kNonNegative);
    if (const auto f = n.get("normalize")) b.normalize = readBool(*f);
    return b;
}

Medium
parseMedium(const Node& n)
{
    n.requireObject({"absorption", "scattering", "density_scale", "source", "emission_scale", "emission_color",
                     "blackbody", "anisotropy"});
    Medium m;
    if (const auto f = n.get("absorption")) m.sigmaA = readColor(*f);
    if (const auto f = n.get("scattering")) m.sigmaS = readColor(*f);
    if (const auto f = n.get("density_scale")) m.densityScale = readNumber(*f, kNonNegative);
    if (const auto f = n.get("source")) m.source = readColor(*f);
    if (const auto f = n.get("emission_scale")) m.emissionScale = readNumber(*f, kNonNegative);
    if (const auto f = n.get("emission_color")) m.emissionColor = readColor(*f);
    if (const auto f = n.get("blackbody")) m.blackbody = parseBlackbody(*f);
    if (const auto f = n.get("anisotropy")) m.anisotropy = readNumber(*f, kAnisotropy);
    return m;
}

/// The control points [[value, y...], ...] of @a width numbers each, the ys >= 0.
/// Order and emptiness are left to TransferFunction::validate.
std::vector<std::vector<double>>
readPoints(const Node& n, std::size_t width, const std::string& form)
{
    n.requireArray("an array of " + form);
    std::vector<std::vector<double>> points;
    for (std::size_t i = 0; i < n.value.size(); ++i) {
        const Node p = n.item(i);
        p.requireArray(form, width);
        std::vector<double> x{readNumber(p.item(0))};
        for (std::size_t k = 1; k < width; ++k) x.push_back(readNumber(p.item(k), kNonNegative));
        points.push_back(std::move(x));
    }
    return points;
}

TransferFunction
parseTransferFunction(const Node& n, const fs::path& baseDir)
{
    n.requireObject({"color", "extinction", "paraview", "name", "extinction_scale"});
    const auto color = n.get("color");
    const auto paraview = n.get("paraview");
    if (color.has_value() == paraview.has_value()) {
        n.fail("expected exactly one of \"color\" (inline points) and \"paraview\" (a colour-map file)");
    }
    TransferFunction tf;
    if (color) {
        for (std::string_view key : {"name", "extinction_scale"}) {
            if (n.get(key)) n.failMember(key, "only with transfer_function.paraview");
        }
        for (const auto& x : readPoints(*color, 4, "[value, r, g, b]")) {
            tf.color.emplace_back(x[0], openvdb::Vec3d(x[1], x[2], x[3]));
        }
    } else {
        const auto name = n.get("name");
        const auto scale = n.get("extinction_scale");
        if (scale && n.get("extinction")) {
            n.failMember("extinction_scale", "scales the map's opacity, which transfer_function.extinction replaces");
        }
        const std::string file = resolve(baseDir, readString(*paraview));
        const std::string mapName = name ? readString(*name) : "";
        const double extinctionScale = scale ? readNumber(*scale, kNonNegative) : 1.0;
        // Its errors name the colour-map file; say which key of the scene file led there.
        try {
            tf = TransferFunction::fromParaViewFile(file, mapName, extinctionScale);
        } catch (const InputError& e) {
            paraview->fail(e.what());
        }
    }
    if (const auto f = n.get("extinction")) {
        tf.extinction.clear();
        for (const auto& x : readPoints(*f, 2, "[value, sigma]")) tf.extinction.emplace_back(x[0], x[1]);
    } else if (tf.extinction.empty()) {
        n.failMember("extinction", color ? "required" : "required: the ParaView map has no opacity \"Points\"");
    }
    tf.validate(n.source + ": " + n.path);
    return tf;
}

Light
parseLight(const Node& n)
{
    // The keys a light may hold depend on its type: read that first.
    if (!n.value.is_object()) n.expected("an object");
    Light light;
    if (const auto f = n.get("type")) {
        light.type = readChoice<Light::Type>(*f);
    }
    if (light.type == Light::Type::Point) {
        n.requireObject({"type", "position", "color", "intensity"});
        if (const auto f = n.get("position")) light.position = readVec3(*f);
    } else {
        n.requireObject({"type", "direction", "color", "intensity"});
        if (const auto f = n.get("direction")) light.direction = readDirection(*f);
    }
    if (const auto f = n.get("color")) light.color = readColor(*f);
    if (const auto f = n.get("intensity")) light.intensity = readNumber(*f, kNonNegative);
    return light;
}

std::vector<Light>
parseLights(const Node& n)
{
    n.requireArray("an array of lights");
    if (n.value.size() > kMaxLights) {
        n.fail(std::to_string(n.value.size()) + " lights; at most " + std::to_string(kMaxLights));
    }
    std::vector<Light> lights;
    for (std::size_t i = 0; i < n.value.size(); ++i) lights.push_back(parseLight(n.item(i)));
    return lights;
}

void
parseCamera(const Node& n, CameraSettings& c)
{
    n.requireObject({"eye", "lookat", "up", "fov", "ortho", "clip"});
    if (const auto f = n.get("eye")) c.eye = readVec3(*f);
    if (const auto f = n.get("lookat")) c.lookat = readVec3(*f);
    if (const auto f = n.get("up")) c.up = readDirection(*f);
    if (const auto f = n.get("fov")) c.fovDegrees = readNumber(*f, kFieldOfView);
    if (const auto f = n.get("ortho")) c.orthoWidth = readNumber(*f, kPositive);
    if (const auto f = n.get("clip")) {
        f->requireArray("2 numbers [near, far], distances along the view axis", 2);
        c.clipNear = readNumber(f->item(0), kNonNegative);
        c.clipFar = readNumber(f->item(1), kPositive);
        if (!(c.clipFar > c.clipNear)) f->item(1).fail("the far plane must lie beyond the near one");
    }
    if (n.get("fov") && n.get("ortho")) {
        n.failMember("ortho", "an orthographic camera has no field of view: remove camera.fov");
    }
}

void
parseRender(const Node& n, RenderSettings& s)
{
    n.requireObject({"resolution", "sampler", "quadrature", "zeta", "simd", "table_size", "step", "offset", "jitter", "seed",
                     "min_transmittance", "background", "shadows", "shadow_step", "dense", "threads", "deep_samples", "motion_blur", "shutter", "fps",
                     "motion_samples", "integrator", "spp", "max_bounces", "tolerance"});
    if (const auto f = n.get("resolution")) {
        f->requireArray("2 integers [width, height]", 2);
        s.width = int(readInteger(f->item(0), 1, kMaxImageSide));
        s.height = int(readInteger(f->item(1), 1, kMaxImageSide));
    }
    if (const auto f = n.get("sampler")) {
        s.sampler = readChoice<SamplerKind>(*f);
    }
    if (const auto f = n.get("quadrature")) s.quadrature = readChoice<Quadrature>(*f);
    if (const auto f = n.get("zeta")) s.zeta = readChoice<ZetaMode>(*f);
    if (const auto f = n.get("simd")) s.simd = readChoice<SimdMode>(*f);
    if (const auto f = n.get("table_size")) s.tableSize = int(readInteger(*f, 1, kMaxTableSize));
    if (const auto f = n.get("step")) s.stepVoxels = readNumber(*f, kPositive);
    if (const auto f = n.get("offset")) s.offset = readNumber(*f, kFraction);
    if (const auto f = n.get("jitter")) s.jitter = readBool(*f);
    if (const auto f = n.get("seed")) s.seed = readSeed(*f);
    if (const auto f = n.get("min_transmittance")) s.minTransmittance = readNumber(*f, kFraction);
    if (const auto f = n.get("background")) s.background = readColor(*f);
    if (const auto f = n.get("shadows")) s.shadows = readChoice<ShadowMode>(*f);
    if (const auto f = n.get("shadow_step")) s.shadowStepVoxels = readNumber(*f, kPositive);
    if (const auto f = n.get("dense")) s.dense = readBool(*f);
    if (const auto f = n.get("threads")) s.threads = int(readInteger(*f, 0, kMaxThreads));
    if (const auto f = n.get("deep_samples")) s.deepSamples = int(readInteger(*f, 1, kMaxDeepSamples));
    if (const auto f = n.get("motion_blur")) s.motion.enabled = readBool(*f);
    if (const auto f = n.get("shutter")) {
        f->requireArray("2 numbers [open, close], frames relative to the frame", 2);
        s.motion.open = readNumber(f->item(0), kAnyNumber);
        s.motion.close = readNumber(f->item(1), kAnyNumber);
        if (!(s.motion.close >= s.motion.open)) f->item(1).fail("the shutter closes before it opens");
    }
    if (const auto f = n.get("fps")) s.motion.fps = readNumber(*f, kPositive);
    if (const auto f = n.get("motion_samples")) s.motion.samples = int(readInteger(*f, 1, kMaxMotionSamples));
    if (const auto f = n.get("integrator")) s.integrator = readChoice<Integrator>(*f);
    if (const auto f = n.get("spp")) s.path.spp = int(readInteger(*f, 1, kMaxPathSamples));
    if (const auto f = n.get("max_bounces")) s.path.maxBounces = int(readInteger(*f, 0, kMaxPathBounces));
    if (const auto f = n.get("tolerance")) s.path.tolerance = readNumber(*f, kPositive);
    if (s.integrator == Integrator::March) {
        for (const char* key : {"spp", "max_bounces", "tolerance"}) {
            if (n.get(key)) n.failMember(key, "is a setting of \"integrator\": \"path\" (the march takes no samples)");
        }
    }
    if (s.quadrature == Quadrature::Exact && s.sampler != SamplerKind::Nearest) {
        n.failMember("quadrature",
                     "\"exact\" integrates piecewise-constant voxels: it needs render.sampler \"nearest\"");
    }
}

std::vector<std::string>
readAovs(const Node& n)
{
    n.requireArray("an array of AOV names");
    std::vector<std::string> aovs;
    for (std::size_t i = 0; i < n.value.size(); ++i) {
        const Node a = n.item(i);
        const std::string name = readString(a);
        if (!isAovName(name)) a.fail("unknown AOV " + shown(a.value) + " (known: " + joined(kAovNames) + ")");
        if (std::find(aovs.begin(), aovs.end(), name) != aovs.end()) a.fail(shown(a.value) + " is listed twice");
        aovs.push_back(name);
    }
    return aovs;
}

std::vector<Output>
parseOutputs(const Node& n, const fs::path& baseDir)
{
    n.requireArray("an array of outputs");
    std::vector<Output> outputs;
    for (std::size_t i = 0; i < n.value.size(); ++i) {
        const Node o = n.item(i);
        o.requireObject({"path", "aovs", "half", "compression", "deep"});
        const Node path = o.require("path");
        Output out{resolve(baseDir, readString(path)), {}, {}, false};
        std::string ext = fs::path(out.path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".exr" && ext != ".png") path.fail("expected a .exr or .png file, got " + shown(path.value));
        if (const auto f = o.get("aovs")) out.aovs = readAovs(*f);
        if (ext == ".png" && !out.aovs.empty()) o.failMember("aovs", "a PNG holds RGBA only; AOVs need an .exr output");
        if (const auto f = o.get("half")) out.exr.half = readBool(*f);
        if (const auto f = o.get("compression")) out.exr.compression = readChoice<ExrCompression>(*f);
        for (const char* key : {"half", "compression"}) {
            if (ext == ".png" && o.get(key)) o.failMember(key, "a PNG has no EXR format; give it to an .exr output");
        }
        if (const auto f = o.get("deep")) out.deep = readBool(*f);
        if (out.deep && ext == ".png") o.failMember("deep", "a deep image is an .exr");
        if (out.deep && out.exr.half) o.failMember("half", "deep samples stay float (their Z and ZBack need it)");
        if (out.deep && o.get("compression") && out.exr.compression != ExrCompression::None &&
            out.exr.compression != ExrCompression::Zips && out.exr.compression != ExrCompression::Zip) {
            o.failMember("compression", "a deep EXR takes \"none\" or \"zips\" (OpenEXR codes deep data with no other)");
        }
        for (std::size_t j = 0; j < outputs.size(); ++j) {
            if (fs::path(outputs[j].path).lexically_normal() == fs::path(out.path).lexically_normal()) {
                path.fail("the same file as outputs[" + std::to_string(j) + "].path");
            }
        }
        outputs.push_back(std::move(out));
    }
    return outputs;
}

} // namespace

Scene
parseScene(const json& doc, const fs::path& baseDir, const std::string& sourceName)
{
    const Node top{doc, sourceName, ""};
    top.requireObject({"volume", "medium", "transfer_function", "lights", "ambient", "camera", "render", "outputs"});
    Scene scene;
    scene.volume = parseVolume(top.require("volume"), baseDir);
    if (const auto f = top.get("medium")) scene.medium = parseMedium(*f);
    if (const auto f = top.get("transfer_function")) scene.transferFunction = parseTransferFunction(*f, baseDir);
    if (const auto f = top.get("lights")) scene.lights = parseLights(*f);
    if (const auto f = top.get("ambient")) scene.ambient = readColor(*f);
    if (const auto f = top.get("camera")) parseCamera(*f, scene.settings.camera);
    if (const auto f = top.get("render")) parseRender(*f, scene.settings);
    if (const auto f = top.get("outputs")) scene.outputs = parseOutputs(*f, baseDir);

    // Checks across sections.
    if (scene.medium.blackbody && !scene.volume.temperature) {
        failAt(sourceName, "medium.blackbody", "needs volume.temperature, the grid it maps to kelvin");
    }
    if (scene.volume.temperature && scene.volume.emission) {
        failAt(sourceName, "volume.temperature", "and volume.emission: bind one emitting grid, not both");
    }
    if (scene.volume.temperature && !scene.medium.blackbody) {
        failAt(sourceName, "volume.temperature", "needs medium.blackbody, the mapping of its values to kelvin");
    }
    const bool ambient = scene.ambient[0] > 0.0 || scene.ambient[1] > 0.0 || scene.ambient[2] > 0.0;
    if (scene.transferFunction && (!scene.lights.empty() || ambient)) {
        top.failMember("transfer_function",
                       "a transfer-function scene is emission-absorption; remove lights and ambient");
    }
    return scene;
}

Scene
loadSceneFile(const std::string& path)
{
    if (!fs::is_regular_file(path)) throw InputError(path + ": no such scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path + ": cannot read the scene file");
    return parseScene(parseJson(text.str(), path), fs::path(path).parent_path(), path);
}

} // namespace zeta
