#pragma once
/// @file leaf_bricks.h
/// @brief Padded copies of a tree's leaves, so that a trilinear stencil is eight loads from
/// one contiguous brick instead of eight tree lookups.

#include "core/hot_inline.h"

#include <openvdb/openvdb.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace zeta {

/// @brief For every leaf of a float tree, a 9^3 brick of values: the leaf's own 8^3 and the
/// first layer of its +x, +y and +z neighbours (read through the tree, tiles and background
/// included).
/// @details Every trilinear cell [c, c+1) whose lower corner c lies in a leaf then has its
/// eight corners in that leaf's brick, at fixed offsets. A brick is filled the first time a
/// sampler reaches its block (see acquire), so the bricks cost what the rays of an image
/// reach, not the whole grid (about 1.4x the values of the leaves reached); their storage is
/// reserved up front but takes memory only where filled. Tiles get no brick but are marked uniform where every
/// stencil starting in them reads the tile's value alone (all but the blocks on a tile's
/// +faces that border a leaf or another value), so a sample there reads nothing at all.
/// The tree itself stays the truth for the remaining cells. Index space throughout.
class LeafBricks {
public:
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
    explicit LeafBricks(const openvdb::FloatTree& tree, const openvdb::BoolTree* blocks = nullptr);

    const openvdb::FloatTree& tree() const { return *mTree; }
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
            return b;
        }
        return nullptr;
    }
    float uniformValue(std::int32_t code) const { return mUniformValues[std::size_t(kFirstUniform - code)]; }
    /// Bricks indexed (leaf blocks that may be filled).
    std::size_t brickCount() const { return mOrigins.size(); }
    /// Bricks filled so far.
    std::size_t filledCount() const { return mFilled.load(std::memory_order_relaxed); }
    /// Bytes held by the filled bricks and the index.
    std::size_t memoryBytes() const
    {
        return filledCount() * kBrickVoxels * sizeof(float) + mIndex.memUsage() +
               mOrigins.capacity() * (sizeof(openvdb::Coord) + 1);
    }

    /// Offset in a brick of the voxel at local coordinates (x, y, z), each in [0, 8].
    static constexpr int offset(int x, int y, int z) { return x * kStrideX + y * kStrideY + z; }

private:
    static constexpr std::uint8_t kEmpty = 0, kFilling = 1, kFilled = 2;

    std::int32_t uniformCode(float value);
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
};

/// @brief The voxel source samplers take on the sparse path: stencils from the bricks, with
/// the tree for cells outside any leaf. One per thread (it caches the last brick it used).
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
        if (mBrick) return mBrick[LeafBricks::offset(ijk.x() & kLocalMask, ijk.y() & kLocalMask, ijk.z() & kLocalMask)];
        if (mUniformBlock) return mUniform;
        return mTree.getValue(ijk);
    }

    /// The eight corners of the trilinear cell [c, c+1): v[dx + 2*dy + 4*dz].
    ZETA_HOT_INLINE void stencil(const openvdb::Coord& c, float v[8])
    {
        locate(c);
        if (mUniformBlock) {
            for (int k = 0; k < 8; ++k) v[k] = mUniform;
            return;
        }
        if (const float* b = mBrick) {
            const float* p = b + LeafBricks::offset(c.x() & kLocalMask, c.y() & kLocalMask, c.z() & kLocalMask);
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
        treeStencil(c, v);
    }

private:
    /// The stencil of a cell outside every leaf. Kept out of line: the brick path above is the
    /// one to inline into the march.
    [[gnu::noinline]] void treeStencil(const openvdb::Coord& c, float v[8])
    {
        // No brick here. Without a leaf the block is one tile or background value, and a
        // stencil inside it reads that eight times; one that reaches the next block, or a
        // leaf whose brick another thread is filling, goes through the tree.
        const int x = c.x() & kLocalMask, y = c.y() & kLocalMask, z = c.z() & kLocalMask;
        if (!mLeafBlock && x < kLocalMask && y < kLocalMask && z < kLocalMask) {
            const float t = mTree.getValue(c);
            for (int k = 0; k < 8; ++k) v[k] = t;
            return;
        }
        for (int k = 0; k < 8; ++k) v[k] = mTree.getValue(c.offsetBy(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    }

    static constexpr int kLocalMask = LeafBricks::kLeafDim - 1;

    /// Point mBrick / mUniformBlock at the block holding @a ijk; remembers the last one.
    ZETA_HOT_INLINE void locate(const openvdb::Coord& ijk)
    {
        const openvdb::Coord block(ijk.x() & ~kLocalMask, ijk.y() & ~kLocalMask, ijk.z() & ~kLocalMask);
        if (block != mBlock) findBlock(block);
    }

    /// A new block: what the index says of it (out of line, like treeStencil).
    [[gnu::noinline]] void findBlock(const openvdb::Coord& block)
    {
        mBlock = block;
        const std::int32_t n = mIndex.getValue(block);
        mBrick = n >= 0 ? mBricks->acquire(n, mTree) : nullptr;
        mLeafBlock = n >= 0;
        mUniformBlock = n <= LeafBricks::kFirstUniform;
        if (mUniformBlock) mUniform = mBricks->uniformValue(n);
    }

    const LeafBricks* mBricks;
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> mIndex;
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> mTree;
    /// Why (1,1,1): no block origin is odd, so the first lookup always misses.
    openvdb::Coord mBlock{1, 1, 1};
    const float* mBrick = nullptr;
    bool mUniformBlock = false;  ///< every stencil starting in the block reads mUniform only
    bool mLeafBlock = false;     ///< the block has a brick (filled, or being filled by another thread)
    float mUniform = 0.0f;
};

} // namespace zeta
