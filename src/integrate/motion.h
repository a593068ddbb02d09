#pragma once
/// @file motion.h
/// @brief Eulerian motion: where the medium seen at a point at time t was at the frame.

#include "core/hot_inline.h"
#include "core/trilinear.h"

#include <openvdb/openvdb.h>

#include <optional>

namespace zeta {

/// @brief The source p - d(p) t of index point p at time t (seconds from the frame), d the
/// velocity grid's value at p in index units per second: the medium at p at time t is what
/// the grids hold at the frame at that source (first-order semi-Lagrangian advection).
/// @details Why a run-time switch and not a kernel's template argument: motion runs only in
/// the kernels with AOVs (the generic path, where each sample already does more), and as a
/// template argument it doubled them to compile; static, source(p) is p and costs a
/// predictable branch. A trilinear velocity never exceeds the largest the grid holds, so no
/// source lies farther than that speed times the shutter's longest time (the renderer dilates
/// the walk by it).
class Motion {
public:
    Motion() = default;
    /// @param toIndex index image of a world vector (the density grid's inverse Jacobian, affine)
    Motion(const openvdb::Vec3STree& velocity, const openvdb::Mat3d& toIndex) : mVelocity(velocity), mToIndex(toIndex) {}

    /// The time of the ray being marched, seconds.
    void setTime(double seconds) { mSeconds = seconds; }
    bool moving() const { return mVelocity && mSeconds != 0.0; }

    /// Where the medium at index point @a p now was at the frame.
    ZETA_HOT_INLINE openvdb::Vec3d source(const openvdb::Vec3d& p)
    {
        if (!moving()) return p;
        return p - mToIndex * (*mVelocity)(p) * mSeconds;
    }

private:
    std::optional<Vec3Sampler> mVelocity;
    openvdb::Mat3d mToIndex = openvdb::Mat3d::identity();
    double mSeconds = 0.0;
};

} // namespace zeta
