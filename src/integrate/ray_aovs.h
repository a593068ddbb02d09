#pragma once
/// @file ray_aovs.h
/// @brief What a ray accumulates for the AOV layers beside its colour (aov.h names them).

#include "integrate/ray_steps.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <limits>
#include <vector>

namespace zeta {

/// @brief The AOV policy that computes nothing: integrateRay's default, compiled away.
struct NoAovs {
    static constexpr bool kEnabled = false;
};

/// @brief Per-ray AOV accumulators. One per worker thread; reset() per ray, no allocation
/// after the first.
/// @details Distances are world distances from the eye. Opacity is 1 - mean(T) over the
/// channels; within a step T is taken as exponential in t, so the half-opacity distance is
/// interpolated between the step's ends. For a deep image the ray also records its steps
/// (recordSteps), at view-axis distances, with the layers the deep image holds.
struct RayAovs {
    static constexpr bool kEnabled = true;

    openvdb::Vec3d emission{0.0};                ///< the part of C from emission and constant sources
    openvdb::Vec3d scatter{0.0};                 ///< the part from lights and ambient
    std::vector<openvdb::Vec3d> scatterPerLight; ///< the lights' parts, one each
    double halfOpacityDistance = kNever;         ///< where opacity first reaches 1/2
    double opacityWeightedDistance = 0.0;        ///< sum of distance * opacity gained
    double opacity = 0.0;                        ///< sum of opacity gained

    /// Depth of a ray whose opacity never reaches the mark.
    static constexpr double kNever = std::numeric_limits<double>::infinity();
    /// The opacity the depth layer marks.
    static constexpr double kDepthOpacity = 0.5;

    /// The layers a deep image holds beside colour and opacity, each RGB.
    struct DeepLayers {
        bool emission = false, scatter = false;
        bool perLight = false;  ///< a scatter layer per light
    };
    bool recordSteps = false;  ///< record the ray's steps for its deep pixel
    DeepLayers deepLayers;
    DeepSteps steps;           ///< the ray's steps, with deepLayers' values each

    explicit RayAovs(std::size_t lights = 0) : scatterPerLight(lights) {}

    /// Record steps with @a layers (for @a lights lights) from now on.
    void recordDeep(const DeepLayers& layers, std::size_t lights)
    {
        recordSteps = true;
        deepLayers = layers;
        steps.stride = 3 * ((layers.emission ? 1 : 0) + (layers.scatter ? 1 : 0) + (layers.perLight ? lights : 0));
    }

    /// Start a ray whose lattice t = 0 lies @a eyeDistance from the eye; @a viewCosine is its
    /// direction's cosine with the view axis (a step's view-axis distances are its ray
    /// distances times it).
    void reset(double eyeDistance, double viewCosine = 1.0)
    {
        mEyeDistance = eyeDistance;
        mViewCosine = viewCosine;
        steps.clear();
        emission = scatter = openvdb::Vec3d(0.0);
        for (auto& s : scatterPerLight) s = openvdb::Vec3d(0.0);
        halfOpacityDistance = kNever;
        opacityWeightedDistance = opacity = 0.0;
    }

    /// Mean transmittance went from @a T0 to @a T1 over [t, t + length), lattice time;
    /// @a centre is where in it the opacity gained is taken to sit.
    void attenuate(double t, double length, double centre, double T0, double T1)
    {
        const double gained = T0 - T1;
        if (!(gained > 0.0)) return;
        opacity += gained;
        opacityWeightedDistance += gained * (mEyeDistance + centre);
        const double mark = 1.0 - kDepthOpacity;
        if (halfOpacityDistance == kNever && T1 <= mark) {
            // T(s) = T0 exp(-k s) within the step: it reaches the mark at s = ln(T0/mark) / k.
            const double k = T1 > 0.0 ? std::log(T0 / T1) : std::numeric_limits<double>::infinity();
            const double s = T0 <= mark ? 0.0 : std::min(length, length * std::log(T0 / mark) / k);
            halfOpacityDistance = mEyeDistance + t + s;
        }
    }

    /// @brief A step over [t, t + length), lattice time, of its own colour gEmission + gScatter
    /// and opacity @a alpha, recorded for the deep pixel; @a perLight(l) is light l's part of gScatter.
    template <typename PerLightF>
    void addStep(double t, double length, const openvdb::Vec3d& gEmission, const openvdb::Vec3d& gScatter,
                 double alpha, PerLightF&& perLight)
    {
        const double z0 = (mEyeDistance + t) * mViewCosine, z1 = (mEyeDistance + t + length) * mViewCosine;
        steps.steps.push_back(DeepStep{z0, z1, gEmission + gScatter, alpha});
        auto push = [&](const openvdb::Vec3d& v) { steps.layers.insert(steps.layers.end(), {v[0], v[1], v[2]}); };
        if (deepLayers.emission) push(gEmission);
        if (deepLayers.scatter) push(gScatter);
        if (deepLayers.perLight) {
            for (std::size_t l = 0; l < scatterPerLight.size(); ++l) push(perLight(l));
        }
    }

    /// Mean distance of the ray's opacity, or kNever if it gathered none.
    double meanDistance() const { return opacity > 0.0 ? opacityWeightedDistance / opacity : kNever; }

private:
    double mEyeDistance = 0.0;
    double mViewCosine = 1.0;
};

} // namespace zeta
