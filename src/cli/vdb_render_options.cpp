#include "cli/vdb_render_options.h"

#include "cli/option_parsing.h"
#include "zeta/error.h"

#include <limits>
#include <tuple>
#include <vector>

namespace zeta::cli {

namespace {

/// Numbers in --light: a direction, or a direction and a colour.
constexpr std::size_t kLightDirOnly = 3, kLightDirAndColour = 6;

/// "R,G,B", or one number for all three channels (as vdb_render's strToVec3d).
openvdb::Vec3d
parseColour(const std::string& option, const std::string& text)
{
    const std::vector<double> v = parseNumberList(option, text);
    if (v.size() == 1) return openvdb::Vec3d(v[0]);
    if (v.size() != 3) throw InputError(option + " '" + text + "': expected R,G,B or one number for all three");
    return openvdb::Vec3d(v[0], v[1], v[2]);
}

} // namespace

void
addVdbRenderOptions(CLI::App* cmd, VdbRenderArgs& args)
{
    const VdbRenderSettings d;
    const std::string group = "vdb_render model (--model vdb_render; defaults are vdb_render's)";
    auto add = [&](const char* name, std::string& value, const std::string& help, const char* type) {
        cmd->add_option(name, value, help)->type_name(type)->group(group);
    };
    add("--absorb", args.absorb, "Absorption per unit density per voxel (default " + formatNumber(d.absorb[0]) + ")",
        "R,G,B");
    add("--scatter", args.scatter, "Scattering per unit density per voxel (default " + formatNumber(d.scatter[0]) + ")",
        "R,G,B");
    add("--light", args.light,
        "Direction toward the light, and its colour (default 0.3,0.3,0,0.7,0.7,0.7; colour 0.7,0.7,0.7 when omitted)",
        "X,Y,Z[,R,G,B]");
    add("--gain", args.gain, "Shadow-ray multiple-scattering gain (default " + formatNumber(d.gain) + ")", "GAIN");
    add("--cutoff", args.cutoff, "Density and transmittance cutoff (default " + formatNumber(d.cutoff) + ")", "CUTOFF");
    add("--shadowstep", args.shadowstep, "Shadow-ray step in voxels (default " + formatNumber(d.shadowStep) + ")",
        "VOXELS");
    add("--shadow-cache-spacing", args.cacheSpacing,
        "With --shadows cache: node spacing of the shadow cache in voxels, 1, 2, 4 or 8 (default " +
            std::to_string(d.shadowCacheSpacing) + ")",
        "VOXELS");
    add("--translate", args.translate, "Camera position in world units (default 0,0,0)", "X,Y,Z");
    add("--rotate", args.rotate,
        "Camera rotation in degrees, applied X then Y then Z (default: look at the centre of the active voxels)",
        "X,Y,Z");
    add("--focal", args.focal, "Perspective focal length in mm (default " + formatNumber(d.focal) + ")", "MM");
    add("--aperture", args.aperture, "Perspective frame width in mm (default " + formatNumber(d.aperture) + ")", "MM");
    cmd->add_option("--camera", args.camera, "Camera: persp (default) or ortho")
        ->type_name("persp|ortho")->group(group);
    add("--frame", args.frame, "Orthographic frame width in world units (default " + formatNumber(d.frame) + ")",
        "WIDTH");
    add("--near", args.near, "Near plane depth in world units (default " + formatNumber(d.nearPlane) + ")", "DEPTH");
    add("--far", args.far, "Far plane depth in world units (default " + formatNumber(d.farPlane) + ")", "DEPTH");
}

VdbRenderSettings
vdbRenderSettings(const VdbRenderArgs& a, const std::string& step, const std::string& lookat, const std::string& up,
                  const std::string& fov, const std::string& res, const std::string& threads)
{
    if (!a.focal.empty() && !fov.empty()) throw InputError("--fov and --focal: give one or the other, as in vdb_render");
    if (!a.rotate.empty() && !lookat.empty()) {
        throw InputError("--lookat and --rotate: give one or the other, as in vdb_render");
    }
    VdbRenderSettings s;
    if (!a.absorb.empty()) s.absorb = parseColour("--absorb", a.absorb);
    if (!a.scatter.empty()) s.scatter = parseColour("--scatter", a.scatter);
    if (!a.light.empty()) {
        const std::vector<double> v = parseNumberList("--light", a.light);
        if (v.size() != kLightDirOnly && v.size() != kLightDirAndColour) {
            throw InputError("--light '" + a.light + "': expected X,Y,Z or X,Y,Z,R,G,B");
        }
        s.lightDir = openvdb::Vec3d(v[0], v[1], v[2]);
        if (v.size() == kLightDirAndColour) s.lightColor = openvdb::Vec3d(v[3], v[4], v[5]);
    }
    if (!a.gain.empty()) s.gain = parseNumber("--gain", a.gain);
    if (!a.cutoff.empty()) s.cutoff = parseNumber("--cutoff", a.cutoff);
    if (!step.empty()) s.step = parseNumber("--step", step);
    if (!a.shadowstep.empty()) s.shadowStep = parseNumber("--shadowstep", a.shadowstep);
    if (!a.cacheSpacing.empty()) s.shadowCacheSpacing = parseInt("--shadow-cache-spacing", a.cacheSpacing, 1, 8);
    if (!a.camera.empty()) s.camera = parseChoice<VdbRenderCamera>("--camera", a.camera);
    if (!a.translate.empty()) s.translate = parseVec3("--translate", a.translate);
    if (!a.rotate.empty()) s.rotate = parseVec3("--rotate", a.rotate);
    if (!lookat.empty()) s.lookat = parseVec3("--lookat", lookat);
    if (!up.empty()) s.up = parseVec3("--up", up);
    if (!a.focal.empty()) s.focal = parseNumber("--focal", a.focal);
    if (!fov.empty()) s.fov = parseNumber("--fov", fov);
    if (!a.aperture.empty()) s.aperture = parseNumber("--aperture", a.aperture);
    if (!a.frame.empty()) s.frame = parseNumber("--frame", a.frame);
    if (!a.near.empty()) s.nearPlane = parseNumber("--near", a.near);
    if (!a.far.empty()) s.farPlane = parseNumber("--far", a.far);
    if (!res.empty()) std::tie(s.width, s.height) = parseResolution("--res", res);
    if (!threads.empty()) {
        s.threads = parseInt("--threads", threads, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    }
    validate(s);
    return s;
}

} // namespace zeta::cli
