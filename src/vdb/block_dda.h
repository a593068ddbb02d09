#pragma once
/// @file block_dda.h
/// @brief OpenVDB's DDA (math::DDA) over cubes of 2^Log2Dim voxels, with its arithmetic and
/// results unchanged, its state in scalars and its step free of branches.

#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <limits>

namespace zeta {

/// @brief math::DDA<RayT, Log2Dim>: the same times and cubes, bit for bit, at every step.
/// @details Why not OpenVDB's own: it keeps the next times, steps and cube in arrays indexed
/// by the axis it steps, so every step waited for the last one's store to reach its load;
/// LeafOccupancy::hits spent 378 ns a ray on a fog sphere there. Here the axis selects with
/// conditional moves. Index space; the ray's invDir as OpenVDB's Ray keeps it.
template <typename RayT, int Log2Dim>
class BlockDda {
public:
    /// The cubes of @a ray from @a startTime to @a maxTime (startTime <= maxTime).
    BlockDda(const RayT& ray, double startTime, double maxTime) : mT0(startTime), mT1(maxTime)
    {
        constexpr int DIM = 1 << Log2Dim;
        const openvdb::Vec3d pos = ray(mT0), &dir = ray.dir(), &inv = ray.invDir();
        mVoxel = openvdb::Coord::floor(pos) & (~(DIM - 1));
        double next[3];
        for (int axis = 0; axis < 3; ++axis) {
            // What math::DDA::init does per axis, dir = +-0 included.
            if (dir[axis] == 0.0) {
                mStep[axis] = 0;
                next[axis] = std::numeric_limits<double>::max();
                mDelta[axis] = std::numeric_limits<double>::max();
            } else if (inv[axis] > 0) {
                mStep[axis] = DIM;
                next[axis] = mT0 + (mVoxel[axis] + DIM - pos[axis]) * inv[axis];
                mDelta[axis] = mStep[axis] * inv[axis];
            } else {
                mStep[axis] = -DIM;
                next[axis] = mT0 + (mVoxel[axis] - pos[axis]) * inv[axis];
                mDelta[axis] = mStep[axis] * inv[axis];
            }
        }
        n0 = next[0], n1 = next[1], n2 = next[2];
    }

    /// @brief To the next cube; false once its entry time passes maxTime (math::DDA::step).
    ZETA_HOT_INLINE bool step()
    {
        // math::MinIndex: the last axis of the smallest next time.
        const bool y = n1 <= n0;
        const double n01 = y ? n1 : n0;
        const bool z = n2 <= n01;
        const bool x = !z && !y;
        const bool yOnly = !z && y;
        mT0 = z ? n2 : n01;
        n0 = x ? n0 + mDelta[0] : n0;
        n1 = yOnly ? n1 + mDelta[1] : n1;
        n2 = z ? n2 + mDelta[2] : n2;
        mVoxel[0] += x ? mStep[0] : 0;
        mVoxel[1] += yOnly ? mStep[1] : 0;
        mVoxel[2] += z ? mStep[2] : 0;
        return mT0 <= mT1;
    }

    /// The origin of the cube the ray is in (index coordinates).
    const openvdb::Coord& voxel() const { return mVoxel; }
    /// The time the ray entered it.
    double time() const { return mT0; }
    /// The time it leaves it, at most maxTime.
    double next() const { return std::min({mT1, n0, n1, n2}); }

private:
    double mT0, mT1;
    double n0 = 0.0, n1 = 0.0, n2 = 0.0;  ///< next times per axis
    openvdb::Coord mVoxel, mStep;
    openvdb::Vec3d mDelta;
};

} // namespace zeta
