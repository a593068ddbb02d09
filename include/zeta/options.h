#pragma once
/// @file options.h
/// @brief Every named choice a render takes, each with its one table of names.
///
/// The CLI (option checks and --help), the scene file, the Python module and the EXR
/// metadata all read these tables; adding a choice means adding a row here and the code
/// that uses it. Names are what users type: `--quadrature linear`, `"shadows": "cache"`,
/// `zeta.render(..., sampler="nearest")`.

#include "zeta/error.h"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zeta {

/// Reconstruction of values between voxels (see core/convention.h for where each sits).
enum class SamplerKind { Nearest, Trilinear };

/// The rules, all over the same span walk and sample lattice:
/// - Riemann: point samples, g = L (1 - zeta) (the default);
/// - Max: point samples, g = L tau dt (Max 1995), for comparison;
/// - Exact: nearest sampler only; voxel by voxel with the ray's exact length in each cell,
///   so the piecewise-constant integral is exact and has no step;
/// - Linear: tau linear between consecutive samples (trapezoid optical depth per segment).
enum class Quadrature { Riemann, Max, Exact, Linear };

/// How a step's zeta = exp(-tau dt) is formed: a precomputed table, or expm1 per sample.
enum class ZetaMode { Table, Exact };

/// @brief How a primary sample learns the transmittance toward a light.
enum class ShadowMode {
    Exact,  ///< march a shadow ray through the spans for every sample and light
    Cache,  ///< directional lights: look it up in a grid filled once per render (point lights march)
    Map,    ///< directional lights: look it up in a light-aligned map, each column swept the first time a sample reads it (point lights march)
};

/// @brief Which instructions the inner loops use: the scalar path, or AVX2 / AVX-512 lanes
/// (src/simd/), chosen at run time so one binary runs on any x86-64 machine.
enum class SimdMode { Auto, Off, Avx2, Avx512 };

/// Which optical model renders a job.
enum class Model {
    Zeta,       ///< zeta's own: the job's scene (medium, lights, transfer function, settings)
    VdbRender,  ///< OpenVDB vdb_render's model and camera, on the scene's density grid
};

/// vdb_render's two camera kinds (`-camera persp|ortho`).
enum class VdbRenderCamera { Perspective, Orthographic };

/// @brief How a render integrates the medium.
enum class Integrator {
    March,  ///< the deterministic product/sum: emission, absorption, single scattering
    Path,   ///< Monte Carlo path tracing: multiple scattering, the background as a light (path_kernel.h)
};

/// What a frame sequence does when an input frame is missing (`--missing`).
enum class MissingFrames { Error, Skip };

/// @brief How an EXR's blocks of scanlines are compressed: OpenEXR's codecs, lossless (zip,
/// none, zips, piz) or lossy (dwaa, dwab, which quantize what the eye sees least).
enum class ExrCompression { Zip, None, Zips, Piz, Dwaa, Dwab };

/// @brief One name of a choice, with the one-line help --help shows for it.
template <typename E>
struct Choice {
    E value;
    std::string_view name;
    std::string_view help;
};

/// @brief The table of a choice: specialized for each enum above, with `option` (the CLI's
/// option and the scene file's key, without dashes) and `entries` (the default first).
template <typename E>
struct Choices;

template <>
struct Choices<SamplerKind> {
    static constexpr std::string_view option = "sampler";
    static constexpr std::array<Choice<SamplerKind>, 2> entries{{
        {SamplerKind::Trilinear, "trilinear", "interpolate the 8 voxels around the sample"},
        {SamplerKind::Nearest, "nearest", "the voxel whose cell holds the sample"},
    }};
};

template <>
struct Choices<Quadrature> {
    static constexpr std::string_view option = "quadrature";
    static constexpr std::array<Choice<Quadrature>, 4> entries{{
        {Quadrature::Riemann, "riemann", "g = L(1 - zeta)"},
        {Quadrature::Max, "max", "g = L tau dt (Max 1995)"},
        {Quadrature::Linear, "linear", "tau linear between samples"},
        {Quadrature::Exact, "exact", "cell by cell, exact for piecewise-constant voxels (nearest only)"},
    }};
};

template <>
struct Choices<ZetaMode> {
    static constexpr std::string_view option = "zeta";
    static constexpr std::array<Choice<ZetaMode>, 2> entries{{
        {ZetaMode::Table, "table", "1 - zeta from a precomputed table"},
        {ZetaMode::Exact, "exact", "expm1 per sample"},
    }};
};

template <>
struct Choices<ShadowMode> {
    static constexpr std::string_view option = "shadows";
    static constexpr std::array<Choice<ShadowMode>, 3> entries{{
        {ShadowMode::Exact, "exact", "a shadow ray per sample and light"},
        {ShadowMode::Cache, "cache", "directional lights: per-voxel shadow depths blended at the sample"},
        {ShadowMode::Map, "map", "directional lights: shadow depths swept along the light, blended at the sample"},
    }};
};

template <>
struct Choices<SimdMode> {
    static constexpr std::string_view option = "simd";
    static constexpr std::array<Choice<SimdMode>, 4> entries{{
        {SimdMode::Auto, "auto", "the widest this CPU has"},
        {SimdMode::Off, "off", "scalar, one sample at a time"},
        {SimdMode::Avx2, "avx2", "4 samples at a time (AVX2 and FMA)"},
        {SimdMode::Avx512, "avx512", "8 samples at a time (AVX-512 F, VL and DQ)"},
    }};
};

template <>
struct Choices<Model> {
    static constexpr std::string_view option = "model";
    static constexpr std::array<Choice<Model>, 2> entries{{
        {Model::Zeta, "zeta", "zeta's own model, in world space"},
        {Model::VdbRender, "vdb_render", "OpenVDB vdb_render's model, camera, option names and defaults"},
    }};
};

template <>
struct Choices<VdbRenderCamera> {
    static constexpr std::string_view option = "camera";
    static constexpr std::array<Choice<VdbRenderCamera>, 4> entries{{
        {VdbRenderCamera::Perspective, "persp", "perspective"},
        {VdbRenderCamera::Orthographic, "ortho", "orthographic"},
        {VdbRenderCamera::Perspective, "perspective", "persp"},
        {VdbRenderCamera::Orthographic, "orthographic", "ortho"},
    }};
};

template <>
struct Choices<Integrator> {
    static constexpr std::string_view option = "integrator";
    static constexpr std::array<Choice<Integrator>, 2> entries{{
        {Integrator::March, "march", "deterministic: emission, absorption and single scattering, with an error estimate"},
        {Integrator::Path, "path", "Monte Carlo: multiple scattering, the background lighting the medium, a variance per pixel"},
    }};
};

template <>
struct Choices<MissingFrames> {
    static constexpr std::string_view option = "missing";
    static constexpr std::array<Choice<MissingFrames>, 2> entries{{
        {MissingFrames::Error, "error", "a missing input frame stops the sequence"},
        {MissingFrames::Skip, "skip", "a missing input frame is skipped"},
    }};
};

template <>
struct Choices<ExrCompression> {
    static constexpr std::string_view option = "exr-compression";
    static constexpr std::array<Choice<ExrCompression>, 6> entries{{
        {ExrCompression::Zip, "zip", "lossless: zlib over blocks of 16 scanlines"},
        {ExrCompression::None, "none", "uncompressed"},
        {ExrCompression::Zips, "zips", "lossless: zlib scanline by scanline"},
        {ExrCompression::Piz, "piz", "lossless: wavelet and Huffman coding, for grainy images"},
        {ExrCompression::Dwaa, "dwaa", "lossy: DCT over blocks of 32 scanlines (DreamWorks)"},
        {ExrCompression::Dwab, "dwab", "lossy: DCT over blocks of 256 scanlines (DreamWorks)"},
    }};
};

/// The name of @a value in its table.
template <typename E>
constexpr std::string_view
nameOf(E value)
{
    for (const auto& c : Choices<E>::entries) {
        if (c.value == value) return c.name;
    }
    return "?";
}

/// Every name of the choice, in table order.
template <typename E>
std::vector<std::string>
choiceNames()
{
    std::vector<std::string> names;
    for (const auto& c : Choices<E>::entries) names.emplace_back(c.name);
    return names;
}

/// "riemann, max, exact or linear"
std::string joinNames(const std::vector<std::string>& names, std::string_view last = " or ");

/// The value @a name names, if any.
template <typename E>
constexpr std::optional<E>
choiceNamed(std::string_view name)
{
    for (const auto& c : Choices<E>::entries) {
        if (c.name == name) return c.value;
    }
    return std::nullopt;
}

/// @brief The value @a name names.
/// @throw InputError "WHERE: NAME is not one of a, b or c", where @a where is how the front
/// end spells the setting ("--sampler" on the command line, "sampler" in Python).
template <typename E>
E
parseChoice(const std::string& where, const std::string& name)
{
    if (auto v = choiceNamed<E>(name)) return *v;
    throw InputError(where + ": " + name + " is not one of " + joinNames(choiceNames<E>()));
}

/// @brief Whether vdb_render's model is to use its shadow cache, given the shadow mode named
/// @a name: exact or cache (map is zeta's model's alone).
/// @throw InputError "WHERE: map is not a mode of MODEL: give exact or cache", or parseChoice's
/// for a name that is no mode; @a where and @a model are how the front end spells the setting
/// and the model ("--shadows", "--model vdb_render" on the command line).
bool vdbRenderShadowCache(const std::string& where, const std::string& model, const std::string& name);

/// @brief The layers a render can add to its EXR beside RGBA, by the names --aov, scene
/// files and the Python module use:
/// - transmittance: RGB transmittance of the whole ray (T.R, T.G, T.B);
/// - emission: the part of RGB from emission (grids, blackbody, transfer function, constant source);
/// - scatter: the part from lights (one RGB layer per light when there are several) and ambient;
/// - depth: world distance from the eye where opacity first reaches 1/2 (inf if never), and
///   the opacity-weighted mean distance (depth.mean);
/// - samples: density samples of the pixel's primary ray (--integrator path: of all its paths);
/// - variance: --integrator path only: the variance of the pixel's RGB estimate (its squared
///   standard error, the samples' variance over their number).
inline constexpr std::array<std::string_view, 6> kAovNames{"transmittance", "emission", "scatter", "depth",
                                                           "samples",       "variance"};

/// Whether @a name is one of kAovNames.
bool isAovName(std::string_view name);

/// kAovNames as strings, in order.
std::vector<std::string> aovNames();

} // namespace zeta
