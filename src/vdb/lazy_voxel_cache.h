#pragma once
/// @file lazy_voxel_cache.h
/// @brief A float per voxel of a topology, computed the first time a thread asks for it and
/// kept: a memo that threads fill together.

#include "core/convention.h"
#include "vdb/samplers.h"

#include <openvdb/openvdb.h>

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>

namespace zeta {

/// @brief One slot per voxel of a boolean topology's leaves (index space), each holding
/// kUnset until some thread computes it.
/// @details Storage is allocated up front, one 8^3 block per leaf (voxelize tiles first if
/// they should be cached too). Two threads may compute the same voxel at once; both store
/// the same value, since compute must be a pure function of the voxel, so what a reader
/// sees never depends on the schedule. Voxels outside the topology are computed every time.
class LazyVoxelCache {
public:
    /// A slot no computed value may equal.
    static constexpr float kUnset = -std::numeric_limits<float>::infinity();
    static constexpr int kBlockVoxels = 512;

    explicit LazyVoxelCache(const openvdb::BoolTree& topology) : mIndex(-1)
    {
        std::int32_t n = 0;
        for (auto leaf = topology.cbeginLeaf(); leaf; ++leaf) mIndex.addTile(1, leaf->origin(), n++, true);
        mSlots = std::make_unique<std::atomic<float>[]>(std::size_t(n) * kBlockVoxels);
        for (std::size_t i = 0; i < std::size_t(n) * kBlockVoxels; ++i) mSlots[i].store(kUnset, std::memory_order_relaxed);
        mBlocks = std::size_t(n);
    }

    std::size_t blockCount() const { return mBlocks; }

    /// @brief A thread's view: remembers the last block it touched.
    class Reader {
    public:
        explicit Reader(LazyVoxelCache& cache) : mCache(&cache), mIndex(cache.mIndex) {}

        /// @brief The value of voxel @a ijk: stored, or compute(ijk) stored now.
        /// @details compute adds the work it does to @a work (samples); @a computed counts
        /// the voxels this reader stored. Why a compare-exchange: when two threads compute
        /// the same voxel at once only the one that stores it keeps its work in the count,
        /// so the counts, like the values, do not depend on the schedule.
        template <typename ComputeF>
        float get(const openvdb::Coord& ijk, ComputeF&& compute, std::uint64_t& computed, std::uint64_t& work)
        {
            std::atomic<float>* slot = slotOf(ijk);
            if (slot) {
                const float v = slot->load(std::memory_order_relaxed);
                if (v != kUnset) return v;
            }
            const std::uint64_t workBefore = work;
            const float v = compute(ijk);
            if (slot) {
                float unset = kUnset;
                if (!slot->compare_exchange_strong(unset, v, std::memory_order_relaxed)) {
                    work = workBefore;
                    return v;
                }
            }
            ++computed;
            return v;
        }

        /// @brief The trilinear blend at index point @a p of the eight voxels around it, each
        /// as get() gives it: the one lookup both shadow caches make.
        template <typename ComputeF>
        double blend(const openvdb::Vec3d& p, ComputeF&& compute, std::uint64_t& computed, std::uint64_t& work)
        {
            const openvdb::Coord c = trilinearCell(p);
            float v[8];
            for (int k = 0; k < 8; ++k) v[k] = get(c.offsetBy(k & 1, (k >> 1) & 1, (k >> 2) & 1), compute, computed, work);
            return trilinearBlend(v, p - c.asVec3d());
        }

    private:
        static constexpr int kLocalMask = 7;

        std::atomic<float>* slotOf(const openvdb::Coord& ijk)
        {
            const openvdb::Coord block(ijk.x() & ~kLocalMask, ijk.y() & ~kLocalMask, ijk.z() & ~kLocalMask);
            if (block != mBlock) {
                mBlock = block;
                const std::int32_t n = mIndex.getValue(block);
                mBase = n < 0 ? nullptr : mCache->mSlots.get() + std::size_t(n) * kBlockVoxels;
            }
            if (!mBase) return nullptr;
            // OpenVDB's leaf order: x slowest, z fastest.
            return mBase + (((ijk.x() & kLocalMask) << 6) | ((ijk.y() & kLocalMask) << 3) | (ijk.z() & kLocalMask));
        }

        LazyVoxelCache* mCache;
        openvdb::tree::ValueAccessor<const openvdb::Int32Tree> mIndex;
        /// Why (1,1,1): no block origin is odd, so the first lookup always misses.
        openvdb::Coord mBlock{1, 1, 1};
        std::atomic<float>* mBase = nullptr;
    };

private:
    openvdb::Int32Tree mIndex;
    std::unique_ptr<std::atomic<float>[]> mSlots;
    std::size_t mBlocks = 0;
};

} // namespace zeta
