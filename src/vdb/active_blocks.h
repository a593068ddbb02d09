#pragma once
/// @file active_blocks.h
/// @brief The blocks of a tree that hold data: its leaves and its active tiles, as index boxes.

#include <openvdb/openvdb.h>

namespace zeta {

/// @brief Call @a f(box) for every leaf of @a tree (its node's voxels, [o, o + 7]) and every
/// active tile above the leaves (the voxels it covers): inclusive boxes of index coordinates.
template <typename TreeT, typename F>
void
forEachActiveBlock(const TreeT& tree, F&& f)
{
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) f(leaf->getNodeBoundingBox());
    auto tile = tree.cbeginValueOn();
    tile.setMaxDepth(TreeT::ValueOnCIter::LEAF_DEPTH - 1);  // tiles only: the leaves' voxels are above
    for (; tile; ++tile) {
        openvdb::CoordBBox box;
        tile.getBoundingBox(box);
        f(box);
    }
}

} // namespace zeta
