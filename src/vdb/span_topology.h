#pragma once
/// @file span_topology.h
/// @brief The leaf-level skip structure a ray walks: where a sampler can read non-background.

#include "core/convention.h"
#include "vdb/leaf_occupancy.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/RayIntersector.h>

#include <memory>
#include <optional>
#include <vector>

namespace zeta {

/// @brief A boolean copy of a density grid's topology, dilated for one sampler.
/// @details It is active wherever the sampler may read a value other than the background:
/// the value-carrying voxels and tiles, plus, for trilinear, a one-voxel apron in all 26
/// directions. OpenVDB's own dilation skips tiles, so the apron around each tile is added
/// here as six face slabs of whole leaf blocks (the walk's resolution, so the same spans). The spans OpenVDB's VolumeRayIntersector (at leaf level) finds
/// in this mask therefore cover every sample that is not background.
class SpanTopology {
public:
    using Ray = openvdb::math::Ray<double>;
    /// NodeLevel 0: spans are resolved to leaf nodes (8^3 voxels) and leaf-sized tiles.
    using Intersector = openvdb::tools::VolumeRayIntersector<openvdb::BoolGrid, 0, Ray>;

    SpanTopology(const openvdb::FloatGrid& density, SamplerKind sampler);
    /// @brief The union of several grids' masks, which share one index space (a density grid
    /// and the emission or temperature grid bound beside it).
    SpanTopology(const std::vector<const openvdb::FloatGrid*>& grids, SamplerKind sampler);

    SamplerKind sampler() const { return mSampler; }
    /// True if no voxel carries a value: every ray sees only background.
    bool empty() const { return !mIntersector; }
    /// The dilated mask, in the density grid's index space.
    const openvdb::BoolGrid& mask() const { return *mMask; }
    /// The intersector every thread copies (copies share the mask; they must not outlive it).
    const Intersector& prototype() const { return *mIntersector; }
    /// The mask's leaf blocks as a bitmap over the intersector's box, for walks that test a
    /// bit instead of probing the tree; nullptr where the box is too large for one.
    const LeafOccupancy* occupancy() const { return mOccupancy && mOccupancy->valid() ? &*mOccupancy : nullptr; }
    /// Bytes of the mask, its bitmap and the intersector.
    std::size_t memoryBytes() const;

private:
    SamplerKind mSampler;
    openvdb::BoolGrid::Ptr mMask;
    std::unique_ptr<Intersector> mIntersector;
    std::optional<LeafOccupancy> mOccupancy;
};

} // namespace zeta
