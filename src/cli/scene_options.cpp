#include "cli/scene_options.h"

#include "cli/option_parsing.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/limits.h"
#include "zeta/scene_file.h"
#include "zeta/vdb_render.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <limits>
#include <tuple>

namespace zeta::cli {

bool
isSceneFile(const std::string& path)
{
    return hasExtension(path, ".json");
}

void
addSceneOptions(CLI::App* cmd, SceneArgs& args, const RenderSettings& d, bool vdbRender)
{
    const VdbRenderSettings v;
    // What an option means under --model vdb_render, where the command has that model.
    auto vdb = [vdbRender](const std::string& text) { return vdbRender ? "; --model vdb_render: " + text : ""; };
    const std::string res = std::to_string(d.width) + "x" + std::to_string(d.height);
    const std::string vdbRes = std::to_string(v.width) + "x" + std::to_string(v.height);
    const std::string input = "Input and model";
    cmd->add_option("input", args.input, "Input: a .vdb file, or a .json scene file (docs/scene-file.md)")
        ->required()->type_name("FILE")->group(input);
    cmd->add_option("--grid", args.grid, "Density grid: NAME or NAME[K] (default: 'density', else the first scalar grid)")
        ->type_name("NAME")->group(input);
    cmd->add_flag("--from-level-set", args.fromLevelSet,
                  "Render a level-set grid as the fog volume sdfToFogVolume makes of it")->group(input);
    cmd->add_flag("--sanitize", args.sanitize, "Render NaN, infinite and negative voxels as 0 instead of refusing")
        ->group(input);

    const std::string medium = "Medium (zeta model)";
    cmd->add_option("--sampler", args.sampler, "Reconstruction: " + choiceHelp(d.sampler))
        ->type_name(choiceType<SamplerKind>())->group(medium);
    cmd->add_option("--extinction", args.extinction,
                    "Absorption per unit density, per world unit, with no scattering (default 1)")
        ->type_name("SIGMA")->group(medium);
    cmd->add_option("--emission", args.emission,
                    "Constant source radiance L as R,G,B (default 1,1,1 for a .vdb input, 0 in scene files)")
        ->type_name("R,G,B")->group(medium);
    cmd->add_option("--background", args.background, "Background I0 as R,G,B (default 0,0,0)")
        ->type_name("R,G,B")->group(medium);
    cmd->add_option("--min-transmittance", args.minTransmittance,
                    "Stop a ray when T falls below this; 0 never (default " + formatNumber(d.minTransmittance) + ")")
        ->type_name("T")->group(medium);

    const std::string camera = "Camera and image";
    cmd->add_option("--eye", args.eye, "Camera position X,Y,Z in world units (default: frame the volume)")
        ->type_name("X,Y,Z")->group(camera);
    cmd->add_option("--lookat", args.lookat,
                    "Point the camera looks at X,Y,Z (default: the volume's centre" + vdb("the centre of the active voxels") +
                        ")")
        ->type_name("X,Y,Z")->group(camera);
    cmd->add_option("--up", args.up, "Up direction X,Y,Z (default 0,1,0)")->type_name("X,Y,Z")->group(camera);
    cmd->add_option("--fov", args.fov,
                    "Vertical field of view in degrees (default " +
                        formatNumber(d.camera.fovDegrees.value_or(CameraSettings::kDefaultFovDegrees)) +
                        vdb("horizontal, replacing --focal") + ")")
        ->type_name("DEGREES")->group(camera);
    cmd->add_option("--ortho", args.ortho, "Orthographic camera of this world width (zeta model)")
        ->type_name("WIDTH")->group(camera);
    cmd->add_option("--clip", args.clip,
                    "Render only the volume between these distances along the view axis, world units (zeta model)")
        ->type_name("NEAR,FAR")->group(camera);
    cmd->add_option("--res", args.res, "Image size WxH (default " + res + vdb(vdbRes) + ")")
        ->type_name("WxH")->group(camera);
    cmd->add_option("--threads", args.threads, "Threads (default 0: all cores)")->type_name("INT")->group(camera);

    const std::string motion = "Motion blur (zeta model)";
    const MotionBlur m;
    cmd->add_flag("--motion-blur", args.motionBlur,
                  "Blur the medium by its velocity grid over the shutter: each ray at its own time t samples the "
                  "grids at p - v(p) t")
        ->group(motion);
    cmd->add_option("--shutter", args.shutter,
                    "Shutter OPEN,CLOSE in frames relative to the frame (default " + formatNumber(m.open) + "," +
                        formatNumber(m.close) + ")")
        ->type_name("OPEN,CLOSE")->group(motion);
    cmd->add_option("--fps", args.fps, "Frames per second of the shutter's frames (default " + formatNumber(m.fps) + ")")
        ->type_name("F")->group(motion);
    cmd->add_option("--velocity", args.velocity,
                    "Velocity grid, world units per second: a vec3 grid, or NAME of float grids NAME.x NAME.y NAME.z "
                    "(default vel or v)")
        ->type_name("NAME")->group(motion);
    cmd->add_option("--motion-samples", args.motionSamples,
                    "Rays a pixel, their times stratified over the shutter (default " + std::to_string(m.samples) + ")")
        ->type_name("N")->group(motion);
}

Scene
sceneFromArgs(const SceneArgs& a, const RenderSettings& defaults)
{
    constexpr int kAnyInt = std::numeric_limits<int>::max();  // ranges are validate()'s job
    Scene scene;
    if (isSceneFile(a.input)) {
        scene = loadSceneFile(a.input);
    } else {
        scene.volume.file = a.input;
        scene.settings = defaults;
        scene.medium.sigmaA = openvdb::Vec3d(1.0);
        scene.medium.source = openvdb::Vec3d(1.0);
    }
    RenderSettings& s = scene.settings;
    if (!a.grid.empty()) scene.volume.density = a.grid;
    if (a.sanitize) scene.volume.sanitize = true;
    if (a.fromLevelSet) scene.volume.fromLevelSet = true;
    if (!a.sampler.empty()) s.sampler = parseChoice<SamplerKind>("--sampler", a.sampler);
    if (!a.extinction.empty()) {
        const double sigma = parseNumber("--extinction", a.extinction);
        if (!(sigma >= 0.0)) throw InputError("--extinction " + a.extinction + ": must be finite and >= 0");
        scene.medium.sigmaA = openvdb::Vec3d(sigma);
        scene.medium.sigmaS = openvdb::Vec3d(0.0);
    }
    if (!a.emission.empty()) scene.medium.source = parseVec3("--emission", a.emission);
    if (!a.background.empty()) s.background = parseVec3("--background", a.background);
    if (!a.minTransmittance.empty()) s.minTransmittance = parseNumber("--min-transmittance", a.minTransmittance);
    if (!a.eye.empty()) s.camera.eye = parseVec3("--eye", a.eye);
    if (!a.lookat.empty()) s.camera.lookat = parseVec3("--lookat", a.lookat);
    if (!a.up.empty()) s.camera.up = parseVec3("--up", a.up);
    if (!a.fov.empty()) s.camera.fovDegrees = parseNumber("--fov", a.fov);
    if (!a.ortho.empty()) s.camera.orthoWidth = parseNumber("--ortho", a.ortho);
    if (!a.clip.empty()) {
        const std::vector<double> v = parseNumberList("--clip", a.clip);
        if (v.size() != 2) throw InputError("--clip " + a.clip + ": must be two numbers NEAR,FAR");
        s.camera.clipNear = v[0];
        s.camera.clipFar = v[1];
    }
    if (a.motionBlur) s.motion.enabled = true;
    const bool motionOption = !a.shutter.empty() || !a.fps.empty() || !a.velocity.empty() || !a.motionSamples.empty();
    if (motionOption && !s.motion.enabled) {
        throw InputError("--shutter, --fps, --velocity and --motion-samples shape motion blur: give --motion-blur");
    }
    if (!a.shutter.empty()) {
        const std::vector<double> v = parseNumberList("--shutter", a.shutter);
        if (v.size() != 2) throw InputError("--shutter " + a.shutter + ": must be two numbers OPEN,CLOSE (frames)");
        s.motion.open = v[0];
        s.motion.close = v[1];
    }
    if (!a.fps.empty()) s.motion.fps = parseNumber("--fps", a.fps);
    if (!a.velocity.empty()) scene.volume.velocity = a.velocity;
    if (!a.motionSamples.empty()) s.motion.samples = parseInt("--motion-samples", a.motionSamples, 1, kMaxMotionSamples);
    if (!a.res.empty()) std::tie(s.width, s.height) = parseResolution("--res", a.res);
    if (!a.threads.empty()) s.threads = parseInt("--threads", a.threads, std::numeric_limits<int>::min(), kAnyInt);
    return scene;
}

} // namespace zeta::cli
