#pragma once
/// @file ray_box.h
/// @brief Clipping a ray to an axis-aligned box.

#include <openvdb/openvdb.h>

#include <algorithm>
#include <limits>
#include <utility>

namespace zeta {

/// @brief Slab test of o + t d against @a box for t >= 0 (any space; zeta uses index space).
/// @details A zero direction component (either sign) only constrains the origin. An empty
/// box (min > max) is never hit: the slabs alone would let oblique rays through it.
/// @return true and [t0, t1] with t1 > t0 if the ray crosses the box.
inline bool
clipToBox(const openvdb::Vec3d& o, const openvdb::Vec3d& d, const openvdb::BBoxd& box, double& t0, double& t1)
{
    t0 = 0.0;
    t1 = std::numeric_limits<double>::infinity();
    if (box.empty()) return false;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < box.min()[a] || o[a] > box.max()[a]) return false;
            continue;
        }
        double ta = (box.min()[a] - o[a]) / d[a], tb = (box.max()[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t1 > t0;
}

} // namespace zeta
