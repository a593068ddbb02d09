#pragma once
/// @file scene.h
/// @brief What a scene holds: the volume and its grid bindings, the medium, an optional
/// transfer function, the lights, the ambient term, the render settings and the outputs.
///
/// Units: coefficients are per unit density (after densityScale) per world unit; positions
/// and directions are in world space. A scene file (scene_file.h) fills this struct; the CLI
/// builds one from its options; library callers fill it themselves.

#include "zeta/image_io.h"
#include "zeta/settings.h"
#include "zeta/transfer_function.h"

#include <openvdb/openvdb.h>

#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief The file a scene renders and which of its grids feed which term.
/// @details Grid selectors are "NAME" or "NAME[K]" (grid_catalog.h); an empty density
/// selector picks the grid named "density", else the first scalar grid.
struct VolumeBinding {
    std::string file;                        ///< .vdb path (the scene file's folder resolves relative ones)
    std::string density;                     ///< selector of the density grid
    std::optional<std::string> emission;     ///< scalar grid: emission = value * emissionScale * emissionColor
    std::optional<std::string> temperature;  ///< scalar grid: emission = blackbody(value * scale + offset)
    /// vec3 grid: the medium's colour (Houdini's Cd), multiplying the scattering albedo, the
    /// ambient term and the emission where it is read (trilinearly).
    std::optional<std::string> color;
    /// The velocity for motion blur: a vec3 grid, or the stem NAME of float grids NAME.x NAME.y
    /// NAME.z; unset: `vel` or `v` (either form). Read only when the settings ask for motion blur.
    std::optional<std::string> velocity;
    /// World transform applied after the grids' own (OpenVDB's row-vector convention:
    /// world = index * gridTransform * transform). Unset: the grids' transforms as stored.
    std::optional<openvdb::Mat4d> transform;
    bool fromLevelSet = false;  ///< convert a level-set density grid to fog instead of refusing it
    bool sanitize = false;      ///< replace NaN, inf and negative voxels by 0 instead of refusing them
};

/// @brief Temperature to emission: Planck's law through the CIE 1931 observer to linear sRGB.
struct BlackbodyMapping {
    double temperatureScale = 1.0;   ///< kelvin = value * temperatureScale + temperatureOffset
    double temperatureOffset = 0.0;  ///< in kelvin
    double intensity = 1.0;          ///< multiplies the emission
    /// true: only the colour follows the temperature (luminance 1 times intensity);
    /// false: luminance follows Planck's law too, 1 at 6500 K.
    bool normalize = false;
};

/// @brief The participating medium. sigma_t = (sigmaA + sigmaS) * densityScale * density.
struct Medium {
    openvdb::Vec3d sigmaA{1.0};      ///< absorption per unit density per world unit (RGB)
    openvdb::Vec3d sigmaS{0.0};      ///< scattering per unit density per world unit (RGB)
    double densityScale = 1.0;       ///< multiplies the density grid's values
    /// Constant source radiance L of every step (the emission-absorption model of the
    /// accuracy study; the CLI's --emission). Zero in scene files unless given.
    openvdb::Vec3d source{0.0};
    double emissionScale = 1.0;      ///< of the emission grid (emission per world unit)
    openvdb::Vec3d emissionColor{1.0};
    std::optional<BlackbodyMapping> blackbody;  ///< set: the temperature grid emits
    double anisotropy = 0.0;         ///< Henyey-Greenstein g in (-1, 1); 0 is isotropic
};

/// @brief A light, in world space. Radiance arriving from it (before the medium) is
/// color * intensity (directional) or color * intensity / r^2 (point).
struct Light {
    enum class Type { Directional, Point };
    Type type = Type::Directional;
    openvdb::Vec3d direction{0.0, 1.0, 0.0};  ///< directional: toward the light (any length > 0)
    openvdb::Vec3d position{0.0};             ///< point: world position
    openvdb::Vec3d color{1.0};
    double intensity = 1.0;
};

template <>
struct Choices<Light::Type> {
    static constexpr std::string_view option = "type";
    static constexpr std::array<Choice<Light::Type>, 2> entries{{
        {Light::Type::Directional, "directional", "parallel light from a direction"},
        {Light::Type::Point, "point", "light from a position, falling off as 1/r^2"},
    }};
};

/// @brief One image the render writes: .exr (with the AOVs named) or .png (RGBA only).
struct Output {
    std::string path;
    std::vector<std::string> aovs;  ///< see aov.h for the names
    ExrFormat exr;                  ///< how an .exr stores its channels (a PNG takes the defaults only)
    /// A deep EXR (RenderOutput::deep) instead of a flat image: float channels, compression
    /// none or zips (zip, the default, is written as zips: OpenEXR codes deep data with no other).
    bool deep = false;
};

struct Scene {
    VolumeBinding volume;
    Medium medium;
    std::optional<TransferFunction> transferFunction;  ///< set: density -> (source, extinction)
    std::vector<Light> lights;
    openvdb::Vec3d ambient{0.0};  ///< constant isotropic radiance lighting every point, unshadowed
    RenderSettings settings;      ///< camera, image size and the numerics of the earlier issues
    std::vector<Output> outputs;
};

} // namespace zeta
