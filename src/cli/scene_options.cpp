#include "cli/scene_options.h"

#include "cli/option_parsing.h"

#include <iostream>
#include <limits>
#include <tuple>

namespace zeta::cli {

void
addSceneOptions(CLI::App* cmd, SceneArgs& args, const RenderSettings& defaults)
{
    const std::string res = std::to_string(defaults.width) + "x" + std::to_string(defaults.height);
    cmd->add_option("input", args.input, "Input .vdb file")->required();
    cmd->add_option("--grid", args.grid, "Grid to render: NAME or NAME[K] (default: 'density', else the first scalar grid)");
    cmd->add_option("--sampler", args.sampler, "Reconstruction: trilinear or nearest (default trilinear)")
        ->check(CLI::IsMember({"trilinear", "nearest"}));
    cmd->add_option("--extinction", args.extinction, "sigma_t per unit density, per world unit (default 1)");
    cmd->add_option("--emission", args.emission, "Source radiance L as R,G,B (default 1,1,1)");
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

RenderSettings
sceneSettings(const SceneArgs& a, const RenderSettings& defaults)
{
    constexpr int kAnyInt = std::numeric_limits<int>::max();  // ranges are validate()'s job
    RenderSettings s = defaults;
    s.sampler = a.sampler == "nearest" ? SamplerKind::Nearest : SamplerKind::Trilinear;
    if (!a.extinction.empty()) s.extinction = parseNumber("--extinction", a.extinction);
    if (!a.emission.empty()) s.emission = parseVec3("--emission", a.emission);
    if (!a.background.empty()) s.background = parseVec3("--background", a.background);
    if (!a.minTransmittance.empty()) s.minTransmittance = parseNumber("--min-transmittance", a.minTransmittance);
    if (!a.eye.empty()) s.camera.eye = parseVec3("--eye", a.eye);
    if (!a.lookat.empty()) s.camera.lookat = parseVec3("--lookat", a.lookat);
    if (!a.up.empty()) s.camera.up = parseVec3("--up", a.up);
    if (!a.fov.empty()) s.camera.fovDegrees = parseNumber("--fov", a.fov);
    if (!a.ortho.empty()) s.camera.orthoWidth = parseNumber("--ortho", a.ortho);
    if (!a.res.empty()) std::tie(s.width, s.height) = parseResolution("--res", a.res);
    if (!a.threads.empty()) s.threads = parseInt("--threads", a.threads, std::numeric_limits<int>::min(), kAnyInt);
    return s;
}

DensityVolume
loadSceneVolume(const SceneArgs& a)
{
    DensityVolume volume = DensityVolume::load(
        a.input, a.grid, a.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse, a.fromLevelSet);
    if (volume.badVoxels().total() > 0 || volume.badVoxels().badBackground) {
        std::cerr << "zeta: warning: " << volume.label() << ": " << volume.badVoxels().describe()
                  << " rendered as 0 (--sanitize)\n";
    }
    return volume;
}

} // namespace zeta::cli
