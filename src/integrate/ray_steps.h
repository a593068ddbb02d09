#pragma once
/// @file ray_steps.h
/// @brief A ray's steps as the march took them, each with its own colour and opacity: what a
/// deep pixel is made of (render/deep_pixel.h merges them).

#include <openvdb/openvdb.h>

#include <cstddef>
#include <vector>

namespace zeta {

/// @brief One step of a ray (or a homogeneous run of steps) in view-axis distances (world
/// units from the eye): its own colour (associated, before what lies in front attenuates
/// it) and opacity 1 - zeta.
struct DeepStep {
    double z0, z1;
    openvdb::Vec3d C;
    double alpha;
};

/// @brief A ray's steps and, per step, @a stride layer values (its own, as DeepStep::C is),
/// reused ray after ray.
struct DeepSteps {
    std::vector<DeepStep> steps;
    std::vector<double> layers;  ///< stride values per step
    std::size_t stride = 0;

    void clear()
    {
        steps.clear();
        layers.clear();
    }
};

} // namespace zeta
