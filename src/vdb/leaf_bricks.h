#pragma once
/// @file leaf_bricks.h
/// @brief Padded copies of a tree's leaves, so that a trilinear stencil is eight loads from
/// one contiguous brick instead of eight tree lookups.

#include "core/hot_inline.h"
#include "simd/brick_run.h"

#include <openvdb/openvdb.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace zeta {

/// @brief For every leaf of a float tree, a 9^3 brick of values: the leaf's own 8^3 and the
/// first layer of its +x, +y and +z neighbours (read through the tree, tiles and background
/// included) -- on grids whose bricks would be small; larger grids' stencils read the leaves.
/// @details Every trilinear cell [c, c+1) whose lower corner c lies in a leaf then has its
/// eight corners in that leaf's brick, at fixed offsets. A brick is filled the first time a
/// sampler reaches its block (see acquire), so the bricks cost what the rays of an image
/// reach, not the whole grid (about 1.4x the values of the leaves reached); their storage is
/// reserved up front but takes memory only where filled. Where the bricks of the grid's
/// leaves would take more than the cap given (kMaxBrickBytes), none is made (copies() is
/// false) and BrickVoxels reads the stencils from the leaves' own buffers and their
/// neighbours'.
/// Tiles get no brick but are marked uniform where every
/// stencil starting in them reads the tile's value alone (all but the blocks on a tile's
/// +faces that border a leaf or another value), so a sample there reads nothing at all.
/// Index space throughout.
class LeafBricks {
public:
    /// @brief The most the bricks of a grid may take, if every one were filled, for any to be
    /// made (bytes).
    /// @details Why a cap: a brick is a copy, paid for by the samples that read it. A small
    /// grid's bricks stay in cache and are read by many rays (smoke1, 2,000 leaves, 640x480:
    /// integrate 0.112 s with bricks, 0.131 s from the leaves; with exact shadows 2.7 s and
    /// 4.1 s). A production cache's leaves are each reached by a few rays, and their copy
    /// costs its fresh memory more than it saves: the 241 MB cloud (202,164 leaves, bricks
    /// 590 MB) at 1920x1080 integrates in 0.55 s from the leaves against 0.7-1.0 s with bricks,
    /// at half the peak memory (0.62 GB against 1.2 GB); its vdb_render model runs in the same
    /// time either way. The cap sits between, near the last-level cache of a server CPU.
    static constexpr std::size_t kMaxBrickBytes = std::size_t(64) << 20;

    static constexpr int kLeafDim = 8;                          ///< voxels per leaf edge
    static constexpr int kBrickDim = kLeafDim + 1;              ///< the +1 layer of the neighbours
    static constexpr int kBrickVoxels = kBrickDim * kBrickDim * kBrickDim;
    /// Offsets in a brick (x slowest, z fastest, like OpenVDB's leaves).
    static constexpr int kStrideX = kBrickDim * kBrickDim, kStrideY = kBrickDim;
    /// The index tree's value where a leaf block has no brick: read the tree.
    static constexpr std::int32_t kNoBrick = -1;
    /// Index values at or below this mark uniform blocks: uniformValue(code).
    static constexpr std::int32_t kFirstUniform = -2;

    /// @brief Index the bricks of @a tree's leaves, and of each leaf of @a blocks (a topology
    /// in the same index space, e.g. the span mask) where the tree has none; none is filled yet.
    /// @details Why the extra blocks: the span mask's apron leaves hold no density leaf but
    /// are walked like the rest; bricks there keep their samples off the tree.
    /// The tree must outlive this.
    /// @param maxBrickBytes the cap on every brick's bytes above which none is made.
    explicit LeafBricks(const openvdb::FloatTree& tree, const openvdb::MaskTree* blocks = nullptr,
                        std::size_t maxBrickBytes = kMaxBrickBytes);

    const openvdb::FloatTree& tree() const { return *mTree; }
    /// Whether bricks are made (false: stencils read the leaves, see the cap).
    bool copies() const { return mValues != nullptr; }
    /// Leaf block (its origin, a multiple of 8) -> brick number (>= 0), kNoBrick or a uniform
    /// code (<= kFirstUniform); tiles of any level, one level-1 tile per brick.
    const openvdb::Int32Tree& index() const { return mIndex; }
    /// @brief Brick @a n, filled now (through @a tree, the calling thread's accessor) if no
    /// thread has filled it yet; nullptr while another thread is filling it (read the tree
    /// meanwhile: it holds the same values).
    const float* acquire(std::int32_t n, openvdb::tree::ValueAccessor<const openvdb::FloatTree>& tree) const
    {
        float* b = mValues.get() + std::size_t(n) * kBrickVoxels;
        std::atomic<std::uint8_t>& state = mState[std::size_t(n)];
        std::uint8_t s = state.load(std::memory_order_acquire);
        if (s == kFilled) return b;
        if (s == kEmpty && state.compare_exchange_strong(s, kFilling, std::memory_order_acquire)) {
            fill(tree, mOrigins[std::size_t(n)], b);
            mFilled.fetch_add(1, std::memory_order_relaxed);
            state.store(kFilled, std::memory_order_release);
            if (mTable) mTable[tableSlot(mOrigins[std::size_t(n)])].store(n, std::memory_order_release);
            return b;
        }
        return nullptr;
    }
    float uniformValue(std::int32_t code) const { return mUniformValues[std::size_t(kFirstUniform - code)]; }
    /// Bricks indexed (leaf blocks that may be filled; none where copies() is false).
    std::size_t brickCount() const { return copies() ? mOrigins.size() : 0; }
    /// Bricks filled so far.
    std::size_t filledCount() const { return mFilled.load(std::memory_order_relaxed); }
    /// Bytes held by the filled bricks and the index.
    std::size_t memoryBytes() const
    {
        return (filledCount() + mUniformBricks) * kBrickVoxels * sizeof(float) + mIndex.memUsage() +
               mOrigins.capacity() * (sizeof(openvdb::Coord) + 1) + mTableEntries * sizeof(std::int32_t);
    }

    /// @brief The filled bricks as the SIMD kernels read them, and the uniform tile blocks
    /// (entries null where the bricks' bounding box holds more than kMaxTableEntries blocks,
    /// or none are made).
    BrickTable table() const
    {
        static_assert(sizeof(std::atomic<std::int32_t>) == sizeof(std::int32_t) &&
                      std::atomic<std::int32_t>::is_always_lock_free);
        // Why plain loads of atomics suffice there: an entry is stored (release) once its brick
        // is filled, and x86 orders the loads that find it before those that read the brick.
        return BrickTable{reinterpret_cast<const std::int32_t*>(mTable.get()), mValues.get(),
                          {mTableOrigin[0], mTableOrigin[1], mTableOrigin[2]},
                          {mTableDim[0], mTableDim[1], mTableDim[2]}};
    }
    /// The most blocks the table may span (16 MiB of entries): a small grid's box.
    static constexpr std::size_t kMaxTableEntries = std::size_t(1) << 22;
    /// The most uniform tile values given a brick of their own for the table (2.9 KiB each);
    /// blocks of the others stay on the scalar stencils.
    static constexpr std::size_t kMaxUniformBricks = 64;

    /// Offset in a brick of the voxel at local coordinates (x, y, z), each in [0, 8].
    static constexpr int offset(int x, int y, int z) { return x * kStrideX + y * kStrideY + z; }

private:
    static constexpr std::uint8_t kEmpty = 0, kFilling = 1, kFilled = 2;

    std::int32_t uniformCode(float value);
    void makeTable();
    /// The table entry of the block at @a origin.
    std::size_t tableSlot(const openvdb::Coord& origin) const
    {
        return (std::size_t((origin.x() >> 3) - mTableOrigin[0]) * std::size_t(mTableDim[1]) +
                std::size_t((origin.y() >> 3) - mTableOrigin[1])) *
                   std::size_t(mTableDim[2]) +
               std::size_t((origin.z() >> 3) - mTableOrigin[2]);
    }
    void markTiles();
    /// Copy the brick of the block at @a origin from the tree.
    static void fill(openvdb::tree::ValueAccessor<const openvdb::FloatTree>& acc, const openvdb::Coord& origin,
                     float* brick);

    const openvdb::FloatTree* mTree;
    openvdb::Int32Tree mIndex;
    std::vector<openvdb::Coord> mOrigins;  ///< brick number -> its block's origin
    /// Why not a std::vector: it would zero every brick, taking all their memory at once.
    std::unique_ptr<float[]> mValues;
    std::unique_ptr<std::atomic<std::uint8_t>[]> mState;  ///< kEmpty, kFilling or kFilled
    mutable std::atomic<std::size_t> mFilled{0};
    std::vector<float> mUniformValues;
    /// Block -> brick number once filled, -1 before, or kEmptyBlock (table()).
    std::unique_ptr<std::atomic<std::int32_t>[]> mTable;
    int mTableOrigin[3] = {}, mTableDim[3] = {};
    std::size_t mTableEntries = 0;
    std::size_t mUniformBricks = 0;  ///< bricks of uniform values, after the leaves' (table only)
};

/// @brief The voxel source samplers take on the sparse path: stencils from the bricks, or
/// from the leaves' own buffers where the grid has none (or another thread is filling one).
/// One per thread (it keeps the block it last used).
class BrickVoxels {
public:
    explicit BrickVoxels(const LeafBricks& bricks)
        : mBricks(&bricks), mIndex(bricks.index()), mTree(bricks.tree())
    {
    }

    /// The value of voxel @a ijk.
    ZETA_HOT_INLINE float value(const openvdb::Coord& ijk)
    {
        locate(ijk);
        const int x = ijk.x() & kLocalMask, y = ijk.y() & kLocalMask, z = ijk.z() & kLocalMask;
        if (mBrick) return mBrick[LeafBricks::offset(x, y, z)];
        if (mUniformBlock) return mUniform;
        return mNear[0][leafOffset(x, y, z) & mNearMask[0]];
    }

    /// The eight corners of the trilinear cell [c, c+1): v[dx + 2*dy + 4*dz].
    ZETA_HOT_INLINE void stencil(const openvdb::Coord& c, float v[8])
    {
        locate(c);
        const int x = c.x() & kLocalMask, y = c.y() & kLocalMask, z = c.z() & kLocalMask;
        if (const float* b = mBrick) {
            const float* p = b + LeafBricks::offset(x, y, z);
            v[0] = p[0];
            v[1] = p[LeafBricks::kStrideX];
            v[2] = p[LeafBricks::kStrideY];
            v[3] = p[LeafBricks::kStrideX + LeafBricks::kStrideY];
            v[4] = p[1];
            v[5] = p[LeafBricks::kStrideX + 1];
            v[6] = p[LeafBricks::kStrideY + 1];
            v[7] = p[LeafBricks::kStrideX + LeafBricks::kStrideY + 1];
            return;
        }
        if (mUniformBlock) {
            for (int k = 0; k < 8; ++k) v[k] = mUniform;
            return;
        }
        // A cell inside its leaf: the eight corners at fixed offsets of the leaf's buffer.
        if (mNearMask[0] != 0 && x < kLocalMask && y < kLocalMask && z < kLocalMask) {
            const float* p = mNear[0] + leafOffset(x, y, z);
            constexpr int kX = 1 << 6, kY = 1 << 3;  // leafOffset(1, 0, 0), leafOffset(0, 1, 0)
            v[0] = p[0];
            v[1] = p[kX];
            v[2] = p[kY];
            v[3] = p[kX + kY];
            v[4] = p[1];
            v[5] = p[kX + 1];
            v[6] = p[kY + 1];
            v[7] = p[kX + kY + 1];
            return;
        }
        edgeStencil(x, y, z, v);
    }

private:
    static constexpr int kLocalMask = LeafBricks::kLeafDim - 1;
    /// Offset of local voxel (x, y, z) in a leaf's buffer (OpenVDB's order: z fastest).
    static constexpr int leafOffset(int x, int y, int z) { return (x << 6) | (y << 3) | z; }

    /// @brief A cell on the block's +faces, or in a block without a leaf: each corner from the
    /// block it lies in, the block itself or its +x, +y, +z neighbours (number dx + 2dy + 4dz).
    /// Kept out of line: the paths above are the ones to inline into the march.
    [[gnu::noinline]] void edgeStencil(int x, int y, int z, float v[8])
    {
        for (int k = 0; k < 8; ++k) {
            const int cx = x + (k & 1), cy = y + ((k >> 1) & 1), cz = z + (k >> 2);
            const int n = (cx >> 3) | ((cy >> 3) << 1) | ((cz >> 3) << 2);
            if (!mNear[n]) near(n);
            v[k] = mNear[n][leafOffset(cx & kLocalMask, cy & kLocalMask, cz & kLocalMask) & mNearMask[n]];
        }
    }

    /// @brief Point mNear[n] at the buffer of the block's neighbour @a n, or at its one value
    /// where it has no leaf (a tile's or the background; mNearMask 0 then reads it alone).
    void near(int n)
    {
        const openvdb::Coord b = mBlock.offsetBy((n & 1) * LeafBricks::kLeafDim, ((n >> 1) & 1) * LeafBricks::kLeafDim,
                                                 (n >> 2) * LeafBricks::kLeafDim);
        if (const auto* leaf = mTree.probeConstLeaf(b)) {
            mNear[n] = leaf->buffer().data();
            mNearMask[n] = kLeafVoxels - 1;
        } else {
            mConstant[n] = mTree.getValue(b);
            mNear[n] = &mConstant[n];
            mNearMask[n] = 0;
        }
    }

    /// Point mBrick / mUniformBlock at the block holding @a ijk; remembers the last one.
    ZETA_HOT_INLINE void locate(const openvdb::Coord& ijk)
    {
        const openvdb::Coord block(ijk.x() & ~kLocalMask, ijk.y() & ~kLocalMask, ijk.z() & ~kLocalMask);
        if (block != mBlock) findBlock(block);
    }

    /// A new block: what the index says of it (out of line, like edgeStencil).
    [[gnu::noinline]] void findBlock(const openvdb::Coord& block)
    {
        mBlock = block;
        const std::int32_t n = mIndex.getValue(block);
        mUniformBlock = n <= LeafBricks::kFirstUniform;
        if (mUniformBlock) mUniform = mBricks->uniformValue(n);
        mBrick = n >= 0 && mBricks->copies() ? mBricks->acquire(n, mTree) : nullptr;
        if (mBrick || mUniformBlock) return;
        // The leaves' buffers: this block's now, its neighbours' when a stencil reaches them.
        for (int k = 1; k < 8; ++k) mNear[k] = nullptr;
        near(0);
    }

    static constexpr int kLeafVoxels = LeafBricks::kLeafDim * LeafBricks::kLeafDim * LeafBricks::kLeafDim;

    const LeafBricks* mBricks;
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> mIndex;
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> mTree;
    /// Why (1,1,1): no block origin is odd, so the first lookup always misses.
    openvdb::Coord mBlock{1, 1, 1};
    const float* mBrick = nullptr;
    bool mUniformBlock = false;  ///< every stencil starting in the block reads mUniform only
    float mUniform = 0.0f;
    /// The block's and its +neighbours' values (n = dx + 2dy + 4dz; null: not looked up yet),
    /// read at (leafOffset & mNearMask[n]); mConstant[n] holds a neighbour's one value.
    const float* mNear[8] = {};
    int mNearMask[8] = {};
    float mConstant[8] = {};
};

} // namespace zeta
