#pragma once
/// @file brick_run_sampler.h
/// @brief The trilinear sampler over leaf bricks that sums a ray's samples in SIMD, a brick's
/// run at a time (simd/brick_run.h); samples outside bricks, one at a time.

#include "core/convention.h"
#include "core/ray_lattice.h"
#include "simd/brick_run.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace zeta {

/// @brief TrilinearSampler<BrickVoxels> with sumSamples (depth_march.h's contract) in SIMD.
/// One per thread.
class BrickRunSampler {
public:
    static constexpr SamplerKind kind = SamplerKind::Trilinear;

    /// @param sum the SIMD form to run (simd_level.h), not null
    BrickRunSampler(const LeafBricks& bricks, SumBrickRun sum) : mScalar(BrickVoxels(bricks)), mSum(sum) {}

    /// Density at index-space point p: TrilinearSampler's.
    ZETA_HOT_INLINE double operator()(const openvdb::Vec3d& p) { return mScalar(p); }

    /// Samples [k0, k1) of @a ray summed in order until the sum exceeds @a limit.
    double sumSamples(const RayLattice& ray, std::int64_t k0, std::int64_t k1, double limit, std::int64_t& taken)
    {
        double sum = 0.0;
        std::int64_t k = k0;
        while (k < k1) {
            const openvdb::Vec3d p = ray.at(ray.sampleTime(k));
            const openvdb::Coord cell = trilinearCell(p);
            const float* brick = mScalar.source().brickOf(cell);
            if (!brick) {
                // No brick to run over: this sample through the tree's stencil.
                sum += mScalar(p);
                ++k;
            } else {
                const openvdb::Vec3d block(cell.x() & ~kLocal, cell.y() & ~kLocal, cell.z() & ~kLocal);
                const std::int64_t end = runEnd(ray, block, k, k1);
                BrickRun run{brick, {}, {}, ray.dt, ray.offset, k, int(end - k)};
                for (int a = 0; a < 3; ++a) {
                    run.origin[a] = ray.entry[a] - block[a];
                    run.dir[a] = ray.dir[a];
                }
                int n = 0;
                sum += mSum(run, limit - sum, n);
                k += n;
            }
            if (sum > limit) break;
        }
        taken = k - k0;
        return sum;
    }

private:
    static constexpr int kLocal = LeafBricks::kLeafDim - 1;
    /// The most samples one run takes: what a BrickRun's count holds, far above a block's.
    static constexpr std::int64_t kMaxRun = std::int64_t(1) << 30;

    /// @brief One past the last sample from @a k (which lies in the block) before the ray
    /// leaves the cells of the block at @a block, [block, block + 8)^3; at least k + 1.
    /// @details A sample that rounding puts just past the block's far face still reads its
    /// brick's +1 layer (BrickRun), and one put just before it starts the next run.
    std::int64_t runEnd(const RayLattice& ray, const openvdb::Vec3d& block, std::int64_t k, std::int64_t k1)
    {
        // Why cached: a ray's runs all divide by its direction; a span asks for several.
        if (ray.dir != mDir) {
            mDir = ray.dir;
            for (int a = 0; a < 3; ++a) mInvDir[a] = 1.0 / mDir[a];
        }
        double tExit = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            if (ray.dir[a] > 0.0) tExit = std::min(tExit, (block[a] + LeafBricks::kLeafDim - ray.entry[a]) * mInvDir[a]);
            if (ray.dir[a] < 0.0) tExit = std::min(tExit, (block[a] - ray.entry[a]) * mInvDir[a]);
        }
        const double last = std::min(std::ceil(tExit / ray.dt - ray.offset), double(std::min(k1, k + kMaxRun)));
        return std::max(k + 1, std::int64_t(last));
    }

    TrilinearSampler<BrickVoxels> mScalar;
    SumBrickRun mSum;
    openvdb::Vec3d mDir{0.0}, mInvDir{0.0};  ///< the last ray's direction and its inverse
};

} // namespace zeta
