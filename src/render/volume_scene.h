#pragma once
/// @file volume_scene.h
/// @brief A scene with its grids in memory: what render() integrates.

#include "vdb/density_volume.h"
#include "zeta/render_job.h"
#include "zeta/scene.h"

#include <openvdb/openvdb.h>

#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief The effects a scene really has, as render() specializes its kernel for them.
struct EffectSet {
    bool chromatic = false;   ///< sigma_t differs between channels
    bool emission = false;    ///< an emission or temperature grid with a non-zero scale
    bool transfer = false;    ///< a transfer function gives extinction and source
    bool lights = false;      ///< sigma_s > 0 and at least one light that shines
    bool constant = false;    ///< a constant source, or ambient > 0 with sigma_s > 0
    bool tint = false;        ///< a colour grid, with lights, ambient or emission for it to tint
    /// "absorption, emission (temperature 'heat', blackbody), single scattering (1 light), ambient"
    std::string describe(const struct VolumeScene& scene) const;
};

/// @brief The density grid, an optional emission or temperature grid in the same index
/// space, and the optical model (Scene's medium, transfer function, lights, ambient).
struct VolumeScene {
    enum class FieldRole { None, Emission, Temperature };

    /// A scene of @a density alone, with the default medium and no lights.
    explicit VolumeScene(DensityVolume density) : density(std::move(density)) {}

    DensityVolume density;
    std::optional<DensityVolume> field;  ///< the emission or temperature grid
    FieldRole fieldRole = FieldRole::None;
    /// The field binds the density grid itself (the same grid, not a copy): one density
    /// sample then gives both terms, and the grid is read and indexed once.
    bool fieldIsDensity = false;
    openvdb::Vec3SGrid::Ptr color;  ///< the colour grid (same index space), or null
    /// The velocity grid (same index space, world units per second), when motion blur is asked for.
    openvdb::Vec3SGrid::Ptr velocity;
    Medium medium;
    std::optional<TransferFunction> transferFunction;
    std::vector<Light> lights;
    openvdb::Vec3d ambient{0.0};

    /// @brief The model of the CLI without a scene file and of the accuracy study: grey
    /// absorption @a extinction per unit density per world unit, constant source @a source.
    static VolumeScene emissionAbsorption(DensityVolume density, double extinction, const openvdb::Vec3d& source);

    /// @brief Load the grids @a scene binds and take its optical model.
    /// @throw InputError naming the file, grid or scene key for any problem (a field grid
    ///        whose transform differs from the density grid's, both emission and temperature).
    static VolumeScene load(const Scene& scene);

    /// @brief The grids @a grids in place of the file @a scene binds; scene.volume's
    /// fromLevelSet, sanitize and transform apply, its file and selectors are not read.
    /// @throw InputError naming the grid for any problem (as load()).
    static VolumeScene fromGrids(const Scene& scene, const VolumeGrids& grids);

    /// @brief Check the optical model: finite, non-negative coefficients, |g| < 1, lights
    /// with finite, non-zero directions. @throw InputError naming the quantity.
    void validate() const;

    /// What the kernel must compute for this scene.
    EffectSet effects() const;

    /// Index box of the voxels that carry a value in the density or the field grid.
    openvdb::CoordBBox valueVoxels() const;

private:
    /// load() and fromGrids() once the grids are in: one index space, the binding's
    /// transform, the optical model, validate().
    void finish(const Scene& scene);
};

} // namespace zeta
