#pragma once
/// @file transfer_function.h
/// @brief A visualization transfer function: density value -> source colour and extinction,
/// both piecewise linear between control points and held constant beyond the ends.

#include <openvdb/openvdb.h>

#include <string>
#include <utility>
#include <vector>

namespace zeta {

struct TransferFunction {
    /// (density value, linear-RGB source radiance L), values strictly increasing.
    std::vector<std::pair<double, openvdb::Vec3d>> color;
    /// (density value, sigma_t per world unit), values strictly increasing.
    std::vector<std::pair<double, double>> extinction;

    /// L at density @a v: linear between the two control points around it, the end value beyond.
    openvdb::Vec3d colorAt(double v) const;
    /// sigma_t at density @a v, interpolated like colorAt.
    double extinctionAt(double v) const;

    /// @brief Throws InputError, its message starting with @a where (e.g.
    /// "scene.json: transfer_function"), for empty lists, values not strictly increasing or
    /// not finite, negative colour or extinction.
    void validate(const std::string& where) const;

    /// @brief Read a ParaView colour-map JSON file (File > Export of the Color Map Editor: an
    /// array of objects with "Name", "RGBPoints" [x, r, g, b, ...] and optionally "Points"
    /// [x, opacity, midpoint, sharpness, ...]).
    /// @details RGBPoints are display (sRGB-encoded) colours; they are decoded to linear RGB
    /// and interpolated linearly there. Opacity becomes extinction: sigma_t = opacity *
    /// @a extinctionScale. Without "Points" the extinction list is left empty for the caller
    /// to fill. @a name picks a map by "Name" when the file holds several ("" = the first).
    /// @throw InputError naming the file and the JSON path of the problem.
    static TransferFunction fromParaViewFile(const std::string& path, const std::string& name,
                                             double extinctionScale);
};

} // namespace zeta
