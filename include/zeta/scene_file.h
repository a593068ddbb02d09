#pragma once
/// @file scene_file.h
/// @brief Reading a Scene from a JSON scene file.
///
/// The schema (docs/scene-file.md says the same for users). Only "volume.file" is required;
/// everything else defaults to the C++ structs' defaults (scene.h, settings.h,
/// camera.h). Unknown keys, duplicate keys, wrong types (no string -> number coercion; an
/// integer where an integer is meant; true/false for booleans) and out-of-range values are
/// errors. Every number must be finite. Relative paths (the volume, a ParaView file, the
/// outputs) resolve against the folder of the scene file. A COLOR is [r, g, b] or a single
/// number meaning grey; a VEC3 is [x, y, z]; colours are linear RGB.
///
///     {
///       "volume": {
///         "file": "smoke1.vdb",          // required; the .vdb file
///         "density": "density",          // grid selector NAME or NAME[K] (default: "density", else
///                                        // the first scalar grid)
///         "emission": "flames",          // scalar grid: emission = value * emission_scale * emission_color (or:)
///         "temperature": "heat",         // scalar grid for medium.blackbody (each needs the other)
///         "color": "Cd",                 // vec3 grid: the medium's colour, tinting albedo, ambient and emission
///         "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
///                                        // 4x4, row-major, OpenVDB's row-vector convention
///                                        // (world = index * grid transform * transform, translation
///                                        // in the last row); affine (last column 0,0,0,1), invertible
///         "from_level_set": false,       // render a level-set density grid as fog
///         "sanitize": false              // NaN, inf and negative voxels become 0 instead of an error
///       },
///       "medium": {
///         "absorption": 1,               // COLOR >= 0, per unit density per world unit
///         "scattering": 0,               // COLOR >= 0, per unit density per world unit
///         "density_scale": 1,            // >= 0, multiplies the density grid
///         "source": 0,                   // COLOR >= 0, constant source radiance of every step
///         "emission_scale": 1,           // >= 0, of the emission grid
///         "emission_color": 1,           // COLOR >= 0, of the emission grid
///         "blackbody": {                 // set: the temperature grid emits (needs volume.temperature)
///           "temperature_scale": 1,      // >= 0; kelvin = value * temperature_scale + temperature_offset
///           "temperature_offset": 0,     // kelvin
///           "intensity": 1,              // >= 0
///           "normalize": false           // true: the temperature sets only the colour
///         },
///         "anisotropy": 0                // Henyey-Greenstein g in (-1, 1)
///       },
///       "transfer_function": {           // density -> (source colour, extinction); no lights, no ambient
///         "color": [[value, r, g, b], ...],   // linear RGB, values strictly increasing
///         "extinction": [[value, sigma], ...] // sigma_t per world unit
///       },
///       // or, a ParaView colour map (File > Export in its Color Map Editor; sRGB colours):
///       // "transfer_function": {"paraview": "cool.json", "name": "Cool to Warm",
///       //                       "extinction_scale": 1, "extinction": [[value, sigma], ...]}
///       //   "name" picks a map of the file (default: the first); sigma_t = opacity * extinction_scale
///       //   (>= 0) from the map's opacity "Points"; "extinction" replaces them and is required
///       //   when the map has none; "extinction_scale" then has nothing to scale and is an error.
///       "lights": [                      // at most 64
///         {"type": "directional",        // default type
///          "direction": [0, 1, 0],       // VEC3, non-zero: toward the light
///          "color": 1, "intensity": 1},  // COLOR >= 0, >= 0
///         {"type": "point", "position": [0, 0, 0], "color": 1, "intensity": 1}
///       ],
///       "ambient": 0,                    // COLOR >= 0, constant unshadowed radiance
///       "camera": {                      // unset eye / lookat: framed automatically
///         "eye": [x, y, z], "lookat": [x, y, z],
///         "up": [0, 1, 0],               // VEC3, non-zero
///         "fov": 40,                     // vertical, degrees, in (0, 180)
///         "ortho": 10                    // > 0: orthographic camera of that world width (not with "fov")
///       },
///       "render": {
///         "resolution": [640, 480],      // integers 1..65536
///         "sampler": "trilinear",        // "trilinear" | "nearest"
///         "quadrature": "riemann",       // "riemann" | "max" | "linear" | "exact" ("exact": nearest sampler only)
///         "zeta": "table",               // "table" | "exact"
///         "table_size": 4096,            // integer 1..2^24
///         "step": 0.5,                   // > 0, in voxels of the shortest voxel edge
///         "offset": 0.5,                 // [0, 1): where in each step the sample sits
///         "jitter": false,               // per-pixel offset from a seeded hash
///         "seed": 0,                     // non-negative integer (64-bit)
///         "min_transmittance": 1e-6,     // [0, 1); 0 never stops a ray early
///         "background": 0,               // COLOR >= 0
///         "shadows": "exact",            // "exact" | "cache"
///         "shadow_step": 1.0,            // > 0, in voxels
///         "dense": false,                // integrate through a dense copy (the reference path)
///         "threads": 0                   // integer 0..4096; 0: all cores
///       },
///       "outputs": [                     // .exr or .png (any case); no two the same path
///         {"path": "smoke.exr", "aovs": ["transmittance", "depth"]},  // aov.h names; .exr only
///         {"path": "smoke.png"}
///       ]
///     }
///
/// Every problem is an InputError of one line: "<file>: <json path>: <problem>", e.g.
/// "scene.json: lights[1].color: expected 3 numbers, got an array of 2"; a JSON syntax error
/// gives "<file>: line L, column C: <problem>"; a bad ParaView map "<file>:
/// transfer_function.paraview: " followed by the message that names the map's file.

#include "zeta/scene.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace zeta {

/// @brief Read and parse the scene file at @a path; relative paths inside it resolve
/// against its folder.
/// @throw InputError for an unreadable file, a JSON syntax error (with line and column), a
/// duplicate key or anything parseScene refuses; the message starts with @a path.
Scene loadSceneFile(const std::string& path);

/// @brief The Scene a parsed scene document describes.
/// @param baseDir the folder relative paths in @a doc resolve against.
/// @param sourceName starts every error message (the scene file's name).
/// @throw InputError "<sourceName>: <json path>: <problem>" for the first problem found.
Scene parseScene(const nlohmann::json& doc, const std::filesystem::path& baseDir, const std::string& sourceName);

} // namespace zeta
