#pragma once
/// @file ray_lattice.h
/// @brief One ray's sample lattice: where its samples sit, in the grid's index space.

#include "core/span.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace zeta {

/// @brief A ray clipped to the support box, in the grid's index space.
struct RayLattice {
    openvdb::Vec3d entry;  ///< index position at t = 0
    openvdb::Vec3d dir;    ///< index-space image of the unit world direction (voxels per world unit)
    double length = 0.0;   ///< world length of the ray inside the box
    double dt = 0.0;       ///< world step
    double offset = 0.5;   ///< where in each step its sample sits, in [0, 1)

    std::int64_t fullSteps() const { return std::int64_t(std::floor(length / dt)); }
    openvdb::Vec3d at(double t) const { return entry + dir * t; }
    /// Time of lattice sample k.
    double sampleTime(std::int64_t k) const { return (double(k) + offset) * dt; }
    /// Lattice indices k, clamped to [lo, hi], with t0 <= sampleTime(k) < t1.
    std::pair<std::int64_t, std::int64_t> samplesIn(const Span& s, std::int64_t lo, std::int64_t hi) const
    {
        const auto k0 = std::clamp<std::int64_t>(std::int64_t(std::ceil(s.t0 / dt - offset)), lo, hi);
        const auto k1 = std::clamp<std::int64_t>(std::int64_t(std::ceil(s.t1 / dt - offset)), k0, hi);
        return {k0, k1};
    }
};

} // namespace zeta
