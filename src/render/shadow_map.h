#pragma once
/// @file shadow_map.h
/// @brief Shadows from a transmittance map: the density integral toward a directional light on
/// a lattice aligned with it, swept down each column of the lattice's blocks the first time a
/// sample reads that column, then blended at each sample.

#include "core/convention.h"
#include "core/hot_inline.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/span_topology.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

namespace zeta {

class ShadowMap;

/// @brief The map of one directional light over the blocks of lattice the span mask of
/// @a topology touches, none of them swept yet (ShadowMap::depth sweeps a column the first time
/// it reads it).
/// @param across, @param along node spacings across and along the light, index units
/// @throws InputError if the block table would not fit in memory (a step too fine for the volume)
/// or the volume lies too far from the index origin for the lattice's ints
std::unique_ptr<ShadowMap> makeShadowMap(const SpanTopology& topology, const openvdb::Vec3d& toLightIndex,
                                         double across, double along);

/// @brief D = integral of density ds toward one directional light (world units), on the nodes
/// of a lattice in the density grid's index space whose third axis points at the light.
/// @details Node (a, b, c) sits at index point across * (a u + b v) + along * c w, with (u, v, w)
/// an orthonormal frame of index space and w the direction toward the light. Why two spacings:
/// across the light D has the density's own detail, along it D is the density's integral, which
/// a lookup finishes with a density sample of its own (depth()), so each is set by what its own
/// error needs (the renderer: across at the primary step, along at the shadow step). Nodes are
/// stored in blocks of 8^3 with an apron (the first nodes of the blocks after, along each axis),
/// so a lookup reads the corners of its cell from one block. Only blocks near the density's
/// span mask are stored: everywhere else no sample of the render asks. A column of blocks (fixed
/// a, b) is swept the first time a lookup reads it: down every line of nodes from the light's
/// side, D grows by the midpoint rule, one density sample halfway to the node before, skipped
/// where the mask's leaf bitmap is empty (O(nodes), no ray per node); columns no sample reads
/// are never swept nor their memory touched. depth() may run on any number of threads at once:
/// the first to read a column sweeps it, any other waits for it, and as every thread's density
/// gives the same samples the map is the same whichever thread swept what.
class ShadowMap {
public:
    /// Nodes a block owns along each axis.
    static constexpr int kBlockNodes = 8;
    /// Nodes a block stores along each axis: its own and, as an apron, the next block's first.
    static constexpr int kBlockSide = kBlockNodes + 1;
    static constexpr int kBlockValues = kBlockSide * kBlockSide * kBlockSide;

    /// @param toLightIndex index image of the unit world direction toward the light
    /// @param across node spacing across the light, @param along node spacing along it; index units
    ShadowMap(const openvdb::Vec3d& toLightIndex, double across, double along);

    /// @brief Lattice coordinates (in nodes) of index point @a p.
    openvdb::Vec3d latticeOf(const openvdb::Vec3d& p) const
    {
        return openvdb::Vec3d(p.dot(mU) * mInvAcross, p.dot(mV) * mInvAcross, p.dot(mW) * mInvAlong);
    }
    /// Index point of lattice coordinates @a q.
    openvdb::Vec3d indexOf(const openvdb::Vec3d& q) const
    {
        return (mU * q[0] + mV * q[1]) * mAcross + mW * (q[2] * mAlong);
    }

    /// @brief D at index point @a p: from @a p to the next plane of nodes toward the light by
    /// one midpoint sample of @a density (index point -> density), and beyond it the four nodes
    /// of the plane's cell there, blended; false (and @a D untouched) where the map stores no
    /// block for the cell of @a p.
    /// @details So D is the midpoint rule at the along spacing, as the sweep's lines have it,
    /// with its first step the stretch to the plane. Why not blend the eight nodes of the cell:
    /// along the light that interpolates D linearly, an error of (spacing^2 / 8) |d density/ds|
    /// that with nodes a voxel apart doubled the map's RMSE against exact shadows; the one
    /// sample leaves only the blend across the light.
    /// @param density the density as the render samples it (with the sampler of the topology
    /// the map was made from); it also sweeps the column of @a p if no lookup has yet
    template <typename DensityT>
    ZETA_HOT_INLINE bool depth(const openvdb::Vec3d& p, DensityT&& density, double& D) const
    {
        const openvdb::Vec3d q = latticeOf(p);
        int n[3];
        double f[3];
        for (int a = 0; a < 3; ++a) {
            // Why compare before converting: a point far outside the table must not reach an
            // int conversion that overflows.
            if (!(q[a] >= mNodeMin[a] && q[a] < mNodeEnd[a])) return false;
            const double floor = std::floor(q[a]);
            n[a] = int(floor);
            f[a] = q[a] - floor;
        }
        const std::int32_t slot = blockSlot(n[0] >> 3, n[1] >> 3, n[2] >> 3);
        if (slot < 0) return false;
        const std::size_t column = columnOf(n[0] >> 3, n[1] >> 3);
        if (mColumns[column].load(std::memory_order_acquire) != kSwept) sweepColumn(column, density);
        // The plane above is node (n_c & 7) + 1 of the same block (the apron holds the last).
        const float* c = mValues.get() + std::size_t(slot) * kBlockValues + offset(n[0] & 7, n[1] & 7, (n[2] & 7) + 1);
        const double b0 = c[0] + f[1] * (double(c[kStrideB]) - c[0]);
        const double b1 = c[kStrideA] + f[1] * (double(c[kStrideA + kStrideB]) - c[kStrideA]);
        const double toPlane = 1.0 - f[2];  // in spacings
        D = b0 + f[0] * (b1 - b0) + toPlane * mWorldAlong * density(p + mW * (0.5 * toPlane * mAlong));
        return true;
    }

    /// World length of one spacing along the light.
    double worldSpacing() const { return mWorldAlong; }
    /// Blocks stored.
    std::size_t blockCount() const { return mValueCount / kBlockValues; }
    /// Columns of blocks swept so far.
    std::size_t columnsSwept() const
    {
        std::size_t n = 0;
        for (std::size_t c = 0; c < mColumnBlocks.size(); ++c) {
            n += mColumns[c].load(std::memory_order_acquire) == kSwept;
        }
        return n;
    }
    /// Bytes of the blocks swept so far (the others' pages are never touched) and of the tables.
    std::size_t memoryBytes() const
    {
        std::size_t blocks = 0;
        for (std::size_t c = 0; c < mColumnBlocks.size(); ++c) {
            if (mColumns[c].load(std::memory_order_acquire) == kSwept) blocks += std::size_t(mColumnBlocks[c]);
        }
        return blocks * kBlockValues * sizeof(float) + mSlots.size() * sizeof(std::int32_t) +
               mColumnBlocks.size() * (sizeof(std::int32_t) + sizeof(std::atomic<std::uint8_t>));
    }

    friend std::unique_ptr<ShadowMap> makeShadowMap(const SpanTopology&, const openvdb::Vec3d&, double, double);

private:
    static constexpr int kStrideB = kBlockSide;
    static constexpr int kStrideA = kBlockSide * kBlockSide;
    static int offset(int a, int b, int c) { return a * kStrideA + b * kStrideB + c; }

    /// Where block (a, b, c), inside the table's box, sits in mSlots.
    ZETA_HOT_INLINE std::size_t tableIndex(int a, int b, int c) const
    {
        return (std::size_t(a - mBlockMin[0]) * mBlockDim[1] + (b - mBlockMin[1])) * mBlockDim[2] + (c - mBlockMin[2]);
    }

    ZETA_HOT_INLINE std::int32_t blockSlot(int a, int b, int c) const
    {
        const int i = a - mBlockMin[0], j = b - mBlockMin[1], k = c - mBlockMin[2];
        if (i < 0 || j < 0 || k < 0 || i >= mBlockDim[0] || j >= mBlockDim[1] || k >= mBlockDim[2]) return -1;
        return mSlots[tableIndex(a, b, c)];
    }

    /// The column of blocks (a, b), inside the table's box.
    ZETA_HOT_INLINE std::size_t columnOf(int a, int b) const
    {
        return std::size_t(a - mBlockMin[0]) * mBlockDim[1] + (b - mBlockMin[1]);
    }

    /// A column's state: no lookup has read it, one is sweeping it, it is swept.
    enum : std::uint8_t { kUnswept, kSweeping, kSwept };

    /// @brief Sweep column @a column once: the first thread to ask sweeps its lines, any other
    /// waits until the first has (a column is a few thousand density samples).
    template <typename DensityT>
    [[gnu::noinline]] void sweepColumn(std::size_t column, DensityT& density) const
    {
        std::uint8_t expected = kUnswept;
        if (!mColumns[column].compare_exchange_strong(expected, kSweeping, std::memory_order_acq_rel)) {
            while (mColumns[column].load(std::memory_order_acquire) != kSwept) std::this_thread::yield();
            return;
        }
        const int a = mBlockMin[0] + int(column / std::size_t(mBlockDim[1]));
        const int b = mBlockMin[1] + int(column % std::size_t(mBlockDim[1]));
        // The column's blocks from the light's side (the highest c) down.
        std::vector<std::pair<int, float*>> blocks;
        blocks.reserve(std::size_t(mColumnBlocks[column]));
        for (int c = mBlockMin[2] + mBlockDim[2] - 1; c >= mBlockMin[2]; --c) {
            const std::int32_t slot = mSlots[tableIndex(a, b, c)];
            if (slot >= 0) blocks.emplace_back(c, mValues.get() + std::size_t(slot) * kBlockValues);
        }
        for (int ia = 0; ia < kBlockSide; ++ia) {
            for (int ib = 0; ib < kBlockSide; ++ib) {
                sweepLine(density, a * kBlockNodes + ia, b * kBlockNodes + ib, blocks, ia, ib);
            }
        }
        mColumns[column].store(kSwept, std::memory_order_release);
    }

    /// Down one line of nodes (a, b) through @a blocks, from the light's side: D at each node by
    /// the midpoint rule, one density sample halfway to the node before. Midpoints in blocks not
    /// stored hold no density (the blocks stored cover every box of the mask), so across a gap D
    /// carries over unchanged. Why the midpoint rule, as the shadow march has: on a face of
    /// nearest voxels that falls on a node, the trapezoid rule would count half of the step.
    template <typename DensityT>
    void sweepLine(DensityT& density, int a, int b, const std::vector<std::pair<int, float*>>& blocks, int ia,
                   int ib) const
    {
        constexpr int N = kBlockNodes, S = kBlockSide;
        double D = 0.0;
        for (const auto& [block, values] : blocks) {
            float* line = values + (ia * S + ib) * S;
            line[N] = float(D);
            for (int ic = N - 1; ic >= 0; --ic) {
                const openvdb::Vec3d p = indexOf(openvdb::Vec3d(a, b, block * N + ic + 0.5));
                // The voxel whose block decides: the sampler's cell corner (trilinear: the
                // mask's apron holds every cell that touches a value) or its nearest voxel.
                const openvdb::Coord decides = mSampler == SamplerKind::Trilinear ? trilinearCell(p) : nearestVoxel(p);
                if (!mOccupancy || mOccupancy->occupied(decides)) D += mWorldAlong * density(p);
                line[ic] = float(D);
            }
        }
    }

    openvdb::Vec3d mU, mV, mW;  ///< the frame, index space; w toward the light
    double mAcross, mAlong, mInvAcross, mInvAlong, mWorldAlong;
    openvdb::Vec3i mBlockMin{0}, mBlockDim{0};  ///< the block table's box, in blocks
    openvdb::Vec3d mNodeMin{0.0}, mNodeEnd{0.0};  ///< lattice coordinates the table covers
    std::vector<std::int32_t> mSlots;  ///< per block of the table: its slot in mValues, or -1
    std::vector<std::int32_t> mColumnBlocks;  ///< per column of the table: the blocks it stores
    /// Per column of the table: kUnswept, kSweeping or kSwept (written by the lookups).
    mutable std::unique_ptr<std::atomic<std::uint8_t>[]> mColumns;
    const LeafOccupancy* mOccupancy = nullptr;  ///< the mask's leaf bitmap, or none: sample everywhere
    SamplerKind mSampler = SamplerKind::Trilinear;
    /// Frees what allocateValues took.
    struct FreeValues {
        void operator()(float* p) const;
    };
    /// @a count floats, uninitialized, in huge pages where the kernel gives them. Why: every
    /// value a lookup reads is written by its column's sweep first, and zeroing them up front
    /// took a fifth of the sweep's time; faulting in the pages 4 KiB at a time took a tenth.
    static std::unique_ptr<float[], FreeValues> allocateValues(std::size_t count);

    /// kBlockValues per stored block.
    std::unique_ptr<float[], FreeValues> mValues;
    std::size_t mValueCount = 0;
};

/// @brief D toward a directional light from its map, or by its exact shadow march where the
/// map stores nothing; per thread.
/// @tparam MarcherT ShadowMarcher over the render's density sampler and spans
template <typename MarcherT>
class MappedShadowDepth {
public:
    /// @param box the support box (index space); @param sampler the density's
    /// @param stopDepth D past which the light counts as blocked, as the march's
    MappedShadowDepth(const ShadowMap& map, MarcherT marcher, const openvdb::Vec3d& toLightIndex,
                      const openvdb::BBoxd& box, SamplerKind sampler, double stopDepth)
        : mMap(&map), mMarcher(std::move(marcher)), mToLight(toLightIndex), mStopDepth(stopDepth),
          mClamp(sampler == SamplerKind::Nearest), mInside(valueCentreBox(box, sampler))
    {
    }

    /// D at index point @a p.
    double operator()(const openvdb::Vec3d& p)
    {
        // Nearest voxels end in a jump: a blend across the medium's face would mix the D of the
        // empty lines outside into samples just inside. Their D continues from the value
        // voxels' centres instead (as the shadow cache's does).
        openvdb::Vec3d q = p;
        if (mClamp) {
            for (int a = 0; a < 3; ++a) q[a] = std::clamp(q[a], mInside.min()[a], mInside.max()[a]);
        }
        double D;
        if (!mMap->depth(q, [this](const openvdb::Vec3d& x) { return mMarcher.density(x); }, D)) {
            return mMarcher.depth(p, mToLight, std::numeric_limits<double>::infinity(), mSamples);
        }
        return D > mStopDepth ? std::numeric_limits<double>::infinity() : D;
    }

    /// Density samples its fallback marches took.
    std::uint64_t samples() const { return mSamples; }

private:
    const ShadowMap* mMap;
    MarcherT mMarcher;
    openvdb::Vec3d mToLight;
    double mStopDepth;
    bool mClamp;
    openvdb::BBoxd mInside;
    std::uint64_t mSamples = 0;
};

} // namespace zeta
