#include "cli/scene_options.h"

#include "cli/option_parsing.h"
#include "core/error.h"
#include "core/file_name.h"
#include "scene/scene_file.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <limits>
#include <tuple>

namespace zeta::cli {

namespace {

void
warnSanitized(const DensityVolume& volume)
{
    if (volume.badVoxels().total() > 0 || volume.badVoxels().badBackground) {
        std::cerr << "zeta: warning: " << volume.label() << ": " << volume.badVoxels().describe()
                  << " rendered as 0 (--sanitize)\n";
    }
}

} // namespace

bool
isSceneFile(const std::string& path)
{
    return hasExtension(path, ".json");
}

void
addSceneOptions(CLI::App* cmd, SceneArgs& args, const RenderSettings& defaults)
{
    const std::string res = std::to_string(defaults.width) + "x" + std::to_string(defaults.height);
    cmd->add_option("input", args.input, "Input: a .vdb file, or a .json scene file (docs/scene-file.md)")->required();
    cmd->add_option("--grid", args.grid, "Density grid: NAME or NAME[K] (default: 'density', else the first scalar grid)");
    cmd->add_option("--sampler", args.sampler, "Reconstruction: trilinear or nearest (default trilinear)")
        ->check(CLI::IsMember({"trilinear", "nearest"}));
    cmd->add_option("--extinction", args.extinction,
                    "Absorption per unit density, per world unit, with no scattering (default 1)");
    cmd->add_option("--emission", args.emission,
                    "Constant source radiance L as R,G,B (default 1,1,1 for a .vdb input, 0 in scene files)");
    cmd->add_option("--background", args.background, "Background I0 as R,G,B (default 0,0,0)");
    cmd->add_option("--min-transmittance", args.minTransmittance, "Stop a ray when T falls below this; 0 never (default 1e-6)");
    cmd->add_option("--eye", args.eye, "Camera position X,Y,Z in world units (default: frame the volume)");
    cmd->add_option("--lookat", args.lookat, "Point the camera looks at X,Y,Z (default: the volume's centre)");
    cmd->add_option("--up", args.up, "Up direction X,Y,Z (default 0,1,0)");
    cmd->add_option("--fov", args.fov, "Vertical field of view in degrees (default 40)");
    cmd->add_option("--ortho", args.ortho, "Orthographic camera of this world width");
    cmd->add_option("--res", args.res, "Image size WxH (default " + res + ")");
    cmd->add_option("--threads", args.threads, "Threads (default 0: all cores)");
    cmd->add_flag("--from-level-set", args.fromLevelSet, "Render a level-set grid as the fog volume sdfToFogVolume makes of it");
    cmd->add_flag("--sanitize", args.sanitize, "Render NaN, infinite and negative voxels as 0 instead of refusing");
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
    if (!a.sampler.empty()) s.sampler = a.sampler == "nearest" ? SamplerKind::Nearest : SamplerKind::Trilinear;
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
    if (!a.res.empty()) std::tie(s.width, s.height) = parseResolution("--res", a.res);
    if (!a.threads.empty()) s.threads = parseInt("--threads", a.threads, std::numeric_limits<int>::min(), kAnyInt);
    return scene;
}

VolumeScene
loadVolumeScene(const Scene& scene)
{
    VolumeScene vs = VolumeScene::load(scene);
    warnSanitized(vs.density);
    if (vs.field) warnSanitized(*vs.field);
    return vs;
}

} // namespace zeta::cli
