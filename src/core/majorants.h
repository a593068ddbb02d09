#pragma once
/// @file majorants.h
/// @brief Bounds on the extinction over blocks of voxels, and the walk of a ray through them:
/// what delta and ratio tracking (delta_tracking.h) sample their tentative collisions against.

#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace zeta {

/// @brief A read-only view of a majorant grid (vdb/majorant_grid.h builds one): cubes of
/// blockSize voxels, index space, each with a rate (per world unit) at least the extinction of
/// every sample whose position lies in the cube, and at least the emission floor where the
/// medium may emit (so that tentative collisions find emission where nothing absorbs).
/// @details Cube (x, y, z) covers index points origin + [x, x+1) * blockSize, ...; rates are
/// stored x slowest, z fastest. Outside the grid the rate is 0: the medium ends at the support
/// box, which the grid covers.
struct MajorantView {
    openvdb::Vec3d origin{0.0};  ///< index position of cube (0, 0, 0)'s lower corner
    double blockSize = 8.0;      ///< voxels per cube edge (8 times a power of two)
    int dims[3] = {0, 0, 0};
    const float* rates = nullptr;

    bool empty() const { return rates == nullptr || dims[0] == 0 || dims[1] == 0 || dims[2] == 0; }
    /// The rate of cube (x, y, z), which must lie in the grid.
    ZETA_HOT_INLINE double rate(int x, int y, int z) const
    {
        return rates[(std::size_t(x) * dims[1] + std::size_t(y)) * dims[2] + std::size_t(z)];
    }
    /// The rate of the cube holding index point @a p (0 outside the grid): what a density
    /// sample at p must not exceed, the check majorant tests make.
    double rateAt(const openvdb::Vec3d& p) const
    {
        int c[3];
        for (int a = 0; a < 3; ++a) {
            const double u = std::floor((p[a] - origin[a]) / blockSize);
            if (!(u >= 0.0 && u < double(dims[a]))) return 0.0;
            c[a] = int(u);
        }
        return rate(c[0], c[1], c[2]);
    }
};

/// @brief The cubes of index ray o + t d for t in [t0, t1], in order, as calls
/// segment(ta, tb, rate) with the rate of the cube the ray crosses in [ta, tb]; a call that
/// returns true stops the walk. t is what the ray's direction makes it (zeta's index rays:
/// world distance). Returns true if a segment stopped it.
/// @details A 3D DDA (Amanatides and Woo) over the cubes, started where the ray enters the
/// grid. Why the cube of a segment may be off by rounding at its ends: the grid's cubes hold
/// the maximum over a voxel more than they cover on every side (majorant_grid.h).
template <typename SegmentF>
ZETA_HOT_INLINE bool
walkMajorants(const MajorantView& m, const openvdb::Vec3d& o, const openvdb::Vec3d& d, double t0, double t1,
              SegmentF&& segment)
{
    if (m.empty()) return false;
    // Clip to the grid's box, in cube units.
    const double inv = 1.0 / m.blockSize;
    openvdb::Vec3d u0, du;  // the ray in cube coordinates
    for (int a = 0; a < 3; ++a) {
        u0[a] = (o[a] - m.origin[a]) * inv;
        du[a] = d[a] * inv;
        if (du[a] == 0.0) {
            if (!(u0[a] >= 0.0 && u0[a] < double(m.dims[a]))) return false;
            continue;
        }
        double ta = -u0[a] / du[a], tb = (double(m.dims[a]) - u0[a]) / du[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t1 > t0)) return false;
    // The first cube, and the times the ray crosses the next cube face on each axis.
    int cell[3], step[3], last[3];
    double next[3], delta[3];
    const double tMid = t0;
    for (int a = 0; a < 3; ++a) {
        const double u = u0[a] + du[a] * tMid;
        cell[a] = std::clamp(int(std::floor(u)), 0, m.dims[a] - 1);
        if (du[a] > 0.0) {
            step[a] = 1, last[a] = m.dims[a];
            next[a] = (double(cell[a] + 1) - u0[a]) / du[a];
            delta[a] = 1.0 / du[a];
        } else if (du[a] < 0.0) {
            step[a] = -1, last[a] = -1;
            next[a] = (double(cell[a]) - u0[a]) / du[a];
            delta[a] = -1.0 / du[a];
        } else {
            step[a] = 0, last[a] = -2;
            next[a] = std::numeric_limits<double>::infinity();
            delta[a] = 0.0;
        }
    }
    double t = t0;
    for (;;) {
        const int axis = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        const double tb = std::min(next[axis], t1);
        if (tb > t && segment(t, tb, m.rate(cell[0], cell[1], cell[2]))) return true;
        if (tb >= t1) return false;
        t = tb;
        cell[axis] += step[axis];
        if (cell[axis] == last[axis]) return false;
        next[axis] += delta[axis];
    }
}

} // namespace zeta
