#pragma once
/// @file shadow_cache.h
/// @brief Shadows that cost a lookup: the density integral toward a directional light at
/// the voxels around a sample, each marched the first time some sample needs it.

#include "core/convention.h"
#include "vdb/lazy_voxel_cache.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

namespace zeta {

/// @brief The storage of one light's cache: a slot per voxel of the span mask (tiles
/// voxelized; one voxel wider for nearest, whose mask has no apron for the cell corners
/// around its voxels, the cache being read trilinearly whatever the density sampler).
std::unique_ptr<LazyVoxelCache> makeShadowCache(const SpanTopology& topology);

/// @brief D = integral of density ds toward a directional light (world units) at index point
/// p, blended trilinearly from the eight voxels around p; each voxel's D comes from the exact
/// shadow march, run the first time any thread needs it and kept in a LazyVoxelCache.
/// @details Exact at voxel centres, interpolated between them. Only the voxels samples
/// actually reach are marched: a small image of a large volume pays for what it sees.
/// Per thread (it owns its marcher and cache reader).
/// @tparam MarcherT ShadowMarcher over the render's density sampler and spans
template <typename MarcherT>
class CachedShadowDepth {
public:
    /// @param toLightIndex index image of the unit world direction toward the light
    /// @param box the support box (index space); @param sampler the density's
    CachedShadowDepth(LazyVoxelCache& cache, MarcherT marcher, const openvdb::Vec3d& toLightIndex,
                      const openvdb::BBoxd& box, SamplerKind sampler)
        : mReader(cache), mMarcher(std::move(marcher)), mToLight(toLightIndex), mInside(valueCentreBox(box, sampler))
    {
    }

    /// D at index point @a p.
    double operator()(const openvdb::Vec3d& p)
    {
        return mReader.blend(p, [this](const openvdb::Coord& ijk) { return voxelDepth(ijk); }, mVoxels, mSamples);
    }

    /// Density samples the voxels' shadow marches took.
    std::uint64_t samples() const { return mSamples; }

private:
    /// A blocked light (D = inf) is stored as the largest float: exp(-sigma * that) is still 0.
    static constexpr float kBlocked = std::numeric_limits<float>::max();

    float voxelDepth(const openvdb::Coord& ijk)
    {
        // Why clamp: an apron voxel outside the medium would see none of it (D = 0), and cells
        // straddling the medium's face would blend that in; D from the nearest point inside
        // continues the field across the face instead.
        openvdb::Vec3d p = ijk.asVec3d();
        for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], mInside.min()[a], mInside.max()[a]);
        const double D = mMarcher.depth(p, mToLight, std::numeric_limits<double>::infinity(), mSamples);
        return std::isfinite(D) ? float(D) : kBlocked;
    }

    LazyVoxelCache::Reader mReader;
    MarcherT mMarcher;
    openvdb::Vec3d mToLight;
    openvdb::BBoxd mInside;
    std::uint64_t mSamples = 0, mVoxels = 0;
};

} // namespace zeta
