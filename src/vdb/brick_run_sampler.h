#pragma once
/// @file brick_run_sampler.h
/// @brief The trilinear sampler over leaf bricks that sums a ray's samples in SIMD
/// (simd/brick_run.h); groups that reach an unfilled brick, a tile or the tree, one sample at
/// a time through the scalar stencils (which fill the bricks they reach).

#include "core/ray_lattice.h"
#include "simd/brick_run.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"

#include <algorithm>
#include <cstdint>

namespace zeta {

/// @brief TrilinearSampler<BrickVoxels> with sumSamples (depth_march.h's contract) in SIMD.
/// One per thread.
class BrickRunSampler {
public:
    static constexpr SamplerKind kind = SamplerKind::Trilinear;

    /// @param sum the SIMD form to run (simd_level.h), not null; @a bricks must have a table
    BrickRunSampler(const LeafBricks& bricks, SumBrickRun sum)
        : mScalar(BrickVoxels(bricks)), mTable(bricks.table()), mSum(sum)
    {
    }

    /// Density at index-space point p: TrilinearSampler's.
    ZETA_HOT_INLINE double operator()(const openvdb::Vec3d& p) { return mScalar(p); }

    /// Samples [k0, k1) of @a ray summed in order until the sum exceeds @a limit.
    double sumSamples(const RayLattice& ray, std::int64_t k0, std::int64_t k1, double limit, std::int64_t& taken)
    {
        double sum = 0.0;
        std::int64_t k = k0;
        BrickRun run{mTable, {ray.entry[0], ray.entry[1], ray.entry[2]}, {ray.dir[0], ray.dir[1], ray.dir[2]},
                     ray.dt, ray.offset, 0, 0};
        while (k < k1) {
            run.k0 = k;
            run.n = int(std::min(k1 - k, kMaxBrickRunSamples));
            const BrickRunSum s = mSum(run, limit - sum);
            sum += s.sum;
            k += s.taken;
            if (sum > limit) break;
            if (!s.blocked) continue;
            // A group the table cannot serve, through the scalar stencils.
            for (const std::int64_t end = std::min(k1, k + kMaxBrickRunLanes); k < end && !(sum > limit); ++k) {
                sum += mScalar(ray.at(ray.sampleTime(k)));
            }
            if (sum > limit) break;
        }
        taken = k - k0;
        return sum;
    }

private:
    TrilinearSampler<BrickVoxels> mScalar;
    BrickTable mTable;
    SumBrickRun mSum;
};

} // namespace zeta
