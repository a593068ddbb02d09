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

/// @brief A boolean copy of a density grid's topology, dilated for one sampler, at the
/// resolution of the walk: leaf blocks.
/// @details Its leaves and tiles hold every point where the sampler may read a value other
/// than the background: the value-carrying voxels and tiles, plus, for trilinear, a one-voxel
/// apron in all 26 directions, added as the whole leaf blocks it reaches (the leaves a voxel
/// dilation would make; each leaf's faces, edges and corners say which) and, around each
/// tile, as six face slabs of whole leaf blocks. The spans OpenVDB's VolumeRayIntersector (at
/// leaf level) finds in this mask therefore cover every sample that is not background.
/// The grids must outlive it.
class SpanTopology {
public:
    using Ray = openvdb::math::Ray<double>;
    /// NodeLevel 0: spans are resolved to leaf nodes (8^3 voxels) and leaf-sized tiles.
    using Intersector = openvdb::tools::VolumeRayIntersector<openvdb::MaskGrid, 0, Ray>;

    SpanTopology(const openvdb::FloatGrid& density, SamplerKind sampler);
    /// @brief The union of several grids' masks, which share one index space (a density grid
    /// and the emission or temperature grid bound beside it).
    /// @param reach voxels by which a moving medium's samples may read away from where they
    ///        are (motion blur: the largest displacement over the shutter): the mask grows by as
    ///        many, in whole leaf blocks and tiles
    SpanTopology(const std::vector<const openvdb::FloatGrid*>& grids, SamplerKind sampler, double reach = 0.0);

    SamplerKind sampler() const { return mSampler; }
    /// True if no voxel carries a value: every ray sees only background.
    bool empty() const { return mEmpty; }
    /// The dilated mask, in the density grid's index space (its leaves and tiles, not its
    /// voxels, are what it says); until dropMask() frees it.
    const openvdb::MaskGrid& mask() const { return *mMask; }
    /// @brief Free the mask's tree where the bitmap serves every walk (occupancy() is set):
    /// once the bricks, shadow caches and maps are built, nothing reads it. Elsewhere a no-op.
    /// @details Why: on a production cache it is the largest side structure (37 MiB of the
    /// 241 MB cloud's), and the image buffers are allocated after it.
    void dropMask();
    /// Whether the mask is still held (false after dropMask() freed it).
    bool holdsMask() const { return mMask != nullptr; }
    /// @brief The mask to the voxel: the value-carrying voxels and tiles and, for trilinear,
    /// OpenVDB's one-voxel dilation of the voxels and the tiles' block apron. Made on each
    /// call (it costs a dilation of every voxel), for what needs voxels: the shadow cache.
    openvdb::BoolTree voxelMask() const;
    /// @brief The box rays are clipped to, in index space: the mask's leaves and tiles, from
    /// their lowest corner to one past the highest (as VolumeRayIntersector pads its own).
    const openvdb::CoordBBox& bbox() const { return mBox; }
    /// @brief The intersector every thread copies (copies share the mask; they must not
    /// outlive it), made only where there is no bitmap (nullptr otherwise).
    /// @details Why not always: it holds a topology copy of the whole mask (47 MiB on a 241
    /// MB cloud) that the bitmap's walks never read.
    const Intersector* intersector() const { return mIntersector.get(); }
    /// The mask's leaf blocks as a bitmap over bbox(), for walks that test a bit instead of
    /// probing the tree; nullptr where the box is too large for one.
    const LeafOccupancy* occupancy() const { return mOccupancy && mOccupancy->valid() ? &*mOccupancy : nullptr; }
    /// Bytes of the mask (as built, whether or not dropped since), its bitmap and the
    /// intersector's copy of the mask.
    std::size_t memoryBytes() const;

private:
    /// dropMask() gives the heap's free pages back to the system after a mask this large.
    static constexpr std::size_t kTrimMaskBytes = std::size_t(16) << 20;

    SamplerKind mSampler;
    std::vector<const openvdb::FloatGrid*> mGrids;
    openvdb::MaskGrid::Ptr mMask;
    std::size_t mMaskBytes = 0;
    bool mEmpty = true;
    openvdb::CoordBBox mBox;
    std::unique_ptr<Intersector> mIntersector;
    std::optional<LeafOccupancy> mOccupancy;
};

} // namespace zeta
