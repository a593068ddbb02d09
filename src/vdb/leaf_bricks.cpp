#include "vdb/leaf_bricks.h"

#include <algorithm>
#include <cstring>

namespace zeta {

void
LeafBricks::fill(openvdb::tree::ValueAccessor<const openvdb::FloatTree>& acc, const openvdb::Coord& origin, float* brick)
{
    constexpr int kLeafDim = LeafBricks::kLeafDim, kBrickDim = LeafBricks::kBrickDim;
    // The brick spans the block and the first layer of its +x, +y, +z neighbours: eight
    // blocks in all, each copied from its leaf's buffer, or one value where it has none.
    for (int dx = 0; dx < 2; ++dx) {
        for (int dy = 0; dy < 2; ++dy) {
            for (int dz = 0; dz < 2; ++dz) {
                const openvdb::Coord block = origin.offsetBy(dx * kLeafDim, dy * kLeafDim, dz * kLeafDim);
                const auto* leaf = acc.probeConstLeaf(block);
                // Why the buffer's array: LeafNode::getValue checks for delayed loading per value.
                const float* values = leaf ? leaf->buffer().data() : nullptr;
                const float constant = leaf ? 0.0f : acc.getValue(block);
                // Local ranges inside the brick: [0, 8) of the block itself, [8, 9) of a neighbour.
                const int x0 = dx * kLeafDim, x1 = dx ? kBrickDim : kLeafDim;
                const int y0 = dy * kLeafDim, y1 = dy ? kBrickDim : kLeafDim;
                const int z0 = dz * kLeafDim, z1 = dz ? kBrickDim : kLeafDim;
                for (int x = x0; x < x1; ++x) {
                    for (int y = y0; y < y1; ++y) {
                        float* row = brick + LeafBricks::offset(x, y, 0);
                        const float* from = values ? values + (((x - x0) << 6) | ((y - y0) << 3)) : nullptr;
                        for (int z = z0; z < z1; ++z) row[z] = from ? from[z - z0] : constant;
                    }
                }
            }
        }
    }
}

LeafBricks::LeafBricks(const openvdb::FloatTree& tree, const openvdb::MaskTree* blocks, std::size_t maxBrickBytes)
    : mTree(&tree), mIndex(kNoBrick)
{
    std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
    leaves.reserve(tree.leafCount());
    tree.getNodes(leaves);

    markTiles();
    // Why the leaves alone decide: the extra blocks below are the apron of the same leaves.
    if (leaves.size() > maxBrickBytes / (kBrickVoxels * sizeof(float))) return;

    // The bricks: one tile per block at level 1 (an internal node's tile spans one leaf).
    // Why through an accessor: consecutive leaves share their internal nodes, which the tree's
    // own addTile would find again from the root for each (smoke1: 0.4 ms of its setup).
    mOrigins.reserve(leaves.size());
    openvdb::tree::ValueAccessor<openvdb::Int32Tree> index(mIndex);
    for (const auto* leaf : leaves) {
        index.addTile(1, leaf->origin(), std::int32_t(mOrigins.size()), true);
        mOrigins.push_back(leaf->origin());
    }
    if (blocks) {
        for (auto leaf = blocks->cbeginLeaf(); leaf; ++leaf) {
            // Blocks already bricked, and uniform ones, need none.
            if (index.getValue(leaf->origin()) != kNoBrick) continue;
            index.addTile(1, leaf->origin(), std::int32_t(mOrigins.size()), true);
            mOrigins.push_back(leaf->origin());
        }
    }
    // The uniform values' bricks follow the leaves' (only the table refers to them).
    mUniformBricks = std::min(mUniformValues.size(), kMaxUniformBricks);
    mValues.reset(new float[(mOrigins.size() + mUniformBricks) * std::size_t(kBrickVoxels)]);
    for (std::size_t u = 0; u < mUniformBricks; ++u) {
        float* b = mValues.get() + (mOrigins.size() + u) * std::size_t(kBrickVoxels);
        std::fill(b, b + kBrickVoxels, mUniformValues[u]);
    }
    mState = std::make_unique<std::atomic<std::uint8_t>[]>(mOrigins.size());
    for (std::size_t n = 0; n < mOrigins.size(); ++n) mState[n].store(kEmpty, std::memory_order_relaxed);
    makeTable();
}

void
LeafBricks::makeTable()
{
    if (mOrigins.empty()) return;
    openvdb::CoordBBox blocks;
    for (const openvdb::Coord& o : mOrigins) blocks.expand(openvdb::Coord(o.x() >> 3, o.y() >> 3, o.z() >> 3));
    const openvdb::Coord dim = blocks.dim();
    const std::size_t entries = std::size_t(dim.x()) * std::size_t(dim.y()) * std::size_t(dim.z());
    if (entries > kMaxTableEntries) return;
    for (int a = 0; a < 3; ++a) {
        mTableOrigin[a] = blocks.min()[a];
        mTableDim[a] = dim[a];
    }
    mTableEntries = entries;
    mTable = std::make_unique<std::atomic<std::int32_t>[]>(entries);
    for (std::size_t e = 0; e < entries; ++e) mTable[e].store(kEmptyBlock, std::memory_order_relaxed);
    // Bricks wait to be filled (-1); so do the blocks of active tiles, but uniform ones, whose
    // value's brick serves at once.
    for (const openvdb::Coord& o : mOrigins) mTable[tableSlot(o)].store(-1, std::memory_order_relaxed);
    const openvdb::CoordBBox voxels(blocks.min() << 3, (blocks.max() << 3).offsetBy(kLeafDim - 1));
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> index(mIndex);
    auto tile = mTree->cbeginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);
    for (; tile; ++tile) {
        openvdb::CoordBBox box;
        tile.getBoundingBox(box);
        box.intersect(voxels);
        if (box.empty()) continue;
        for (int x = box.min().x(); x <= box.max().x(); x += kLeafDim) {
            for (int y = box.min().y(); y <= box.max().y(); y += kLeafDim) {
                for (int z = box.min().z(); z <= box.max().z(); z += kLeafDim) {
                    const openvdb::Coord block(x, y, z);
                    const std::int32_t code = index.getValue(block);
                    const std::size_t u = std::size_t(kFirstUniform - code);
                    const bool hasBrick = code <= kFirstUniform && u < mUniformBricks;
                    mTable[tableSlot(block)].store(hasBrick ? std::int32_t(mOrigins.size() + u) : -1,
                                                   std::memory_order_relaxed);
                }
            }
        }
    }
}

std::int32_t
LeafBricks::uniformCode(float value)
{
    for (std::size_t u = 0; u < mUniformValues.size(); ++u) {
        // Bitwise, so -0.0f and 0.0f stay apart as the tree keeps them.
        if (std::memcmp(&mUniformValues[u], &value, sizeof(float)) == 0) return kFirstUniform - std::int32_t(u);
    }
    mUniformValues.push_back(value);
    return kFirstUniform - std::int32_t(mUniformValues.size() - 1);
}

void
LeafBricks::markTiles()
{
    const openvdb::FloatTree& tree = *mTree;
    struct Tile {
        openvdb::CoordBBox box;
        float value;
    };
    std::vector<Tile> tiles;
    // Active tiles only, above the leaves: an inactive tile that is not background stays on
    // the tree path (correct, only slower), and visiting every inactive tile would cost more
    // than the render of a small image.
    auto it = tree.cbeginValueOn();
    it.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);
    for (; it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        mIndex.addTile(it.getLevel(), box.min(), uniformCode(*it), true);
        tiles.push_back(Tile{box, *it});
    }
    // A block on a tile's +face starts stencils that reach the next blocks: it stays uniform
    // only if those hold no leaf and the same value.
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> acc(tree);
    const int last = kLeafDim;
    for (const Tile& t : tiles) {
        const openvdb::Coord lo = t.box.min(), hi = t.box.max().offsetBy(1 - kLeafDim);
        const int tileDepth = acc.getValueDepth(lo);
        for (int axis = 0; axis < 3; ++axis) {
            openvdb::CoordBBox face(lo, hi);
            face.min()[axis] = hi[axis];
            // Why: across the face lies a region the tile's size; held whole by one tile (or
            // no node) of the same value, it makes every block whose stencil stays on the
            // face uniform, and only the face's +edges need looking at (2,000 tiles of 128^3
            // took seconds block by block under the sanitizers).
            openvdb::Coord across = lo;
            across[axis] = t.box.max()[axis] + 1;
            const int acrossDepth = acc.getValueDepth(across);
            const float acrossValue = acc.getValue(across);
            const bool acrossUniform = (acrossDepth < 0 || acrossDepth <= tileDepth) && !acc.probeConstLeaf(across) &&
                                       std::memcmp(&acrossValue, &t.value, sizeof(float)) == 0;
            const int side1 = (axis + 1) % 3, side2 = (axis + 2) % 3;
            for (int x = face.min().x(); x <= face.max().x(); x += last) {
                for (int y = face.min().y(); y <= face.max().y(); y += last) {
                    for (int z = face.min().z(); z <= face.max().z(); z += last) {
                        const openvdb::Coord block(x, y, z);
                        if (acrossUniform && block[side1] != hi[side1] && block[side2] != hi[side2]) continue;
                        bool uniform = true;
                        for (int k = 1; k < 8 && uniform; ++k) {
                            const openvdb::Coord next(x + (k & 1) * last, y + ((k >> 1) & 1) * last,
                                                      z + ((k >> 2) & 1) * last);
                            if (t.box.isInside(next)) continue;
                            const float v = acc.getValue(next);
                            uniform = !acc.probeConstLeaf(next) && std::memcmp(&v, &t.value, sizeof(float)) == 0;
                        }
                        if (!uniform) mIndex.addTile(1, openvdb::Coord(x, y, z), kNoBrick, true);
                    }
                }
            }
        }
    }
}

} // namespace zeta
