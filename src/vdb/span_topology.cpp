#include "vdb/span_topology.h"

#include "core/parallel_for.h"

#include <openvdb/tools/Morphology.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <vector>

namespace zeta {

namespace {

/// Registered with the mask: each fill clears it.
using MaskAccessor = openvdb::tree::ValueAccessor<openvdb::BoolTree>;

/// The edge of a tile at @a level of the mask tree (0: a voxel, 1: a leaf block, 2, 3: the
/// internal nodes' tiles), in voxels.
int
tileDim(int level)
{
    using Upper = openvdb::BoolTree::RootNodeType::ChildNodeType;
    using Lower = Upper::ChildNodeType;
    constexpr int dims[] = {1, int(Lower::ChildNodeType::DIM), int(Lower::DIM), int(Upper::DIM)};
    return dims[level];
}

/// The level of the node that holds voxel @a c's value, -1 if the root's background does.
int
valueLevel(const MaskAccessor& acc, const openvdb::Coord& c)
{
    const int depth = acc.getValueDepth(c);
    return depth < 0 ? -1 : int(openvdb::BoolTree::RootNodeType::LEVEL) - depth;
}

/// @brief Activate a shell around the box of a tile at @a level: the cubes of the next level
/// down (at least leaf blocks) that touch its faces, edges and corners.
/// @details Why cubes, not the one-voxel shell: the walk resolves spans to leaf blocks, so a
/// block holding one apron voxel is the same span as a full one, and an aligned fill is
/// stored as tiles, not as leaves. Cubes the mask already holds in a tile are skipped, since
/// filling into a tile splits it. Why coarser cubes beside the larger tiles: a leaf block
/// where the mask has no node yet would make one (4096 entries, 32 KiB) for a face's few
/// blocks, so there the whole node-sized cube (128^3) is taken, as one tile of its parent;
/// and a 4096^3 tile's shell is 128^3 cubes throughout. Spans run at most 128 voxels longer
/// there (a damaged file's 2,000 scattered tiles of 128^3 took 600 MB and seconds otherwise).
void
addTileApron(openvdb::BoolTree& mask, MaskAccessor& acc, const openvdb::CoordBBox& tile, int level)
{
    const int cubeLevel = std::max(1, level - 1), t = tileDim(cubeLevel), node = tileDim(2);
    const openvdb::Coord lo = tile.min().offsetBy(-t), hi = tile.max().offsetBy(1);
    for (int x = lo.x(); x <= hi.x(); x += t) {
        for (int y = lo.y(); y <= hi.y(); y += t) {
            for (int z = lo.z(); z <= hi.z(); z += t) {
                const openvdb::Coord c(x, y, z);
                if (tile.isInside(c)) {
                    z = tile.max().z() + 1 - t;  // on past the tile to its +z face
                    continue;
                }
                const int held = valueLevel(acc, c);
                if (acc.isValueOn(c) && held >= cubeLevel) continue;
                const bool noLowerNode = held < 0 || held >= 2;
                if (level >= 2 && cubeLevel == 1 && noLowerNode) {
                    const openvdb::Coord corner(x & ~(node - 1), y & ~(node - 1), z & ~(node - 1));
                    mask.fill(openvdb::CoordBBox::createCube(corner, node), true, true);
                } else {
                    mask.fill(openvdb::CoordBBox::createCube(c, t), true, true);
                }
            }
        }
    }
}

/// The boxes of @a nodes' tiles that are inactive and hold a value other than @a background.
template <typename NodeT>
std::vector<openvdb::CoordBBox>
offValueTiles(const std::vector<const NodeT*>& nodes, float background)
{
    std::vector<std::vector<openvdb::CoordBBox>> found(nodes.size());
    parallelFor(tbb::blocked_range<std::size_t>(0, nodes.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
            for (auto it = nodes[n]->cbeginValueAll(); it; ++it) {
                if (it.isValueOn() || *it == background) continue;
                found[n].push_back(openvdb::CoordBBox::createCube(it.getCoord(), NodeT::ChildNodeType::DIM));
            }
        }
    });
    std::vector<openvdb::CoordBBox> tiles;
    for (const auto& f : found) tiles.insert(tiles.end(), f.begin(), f.end());
    return tiles;
}

/// @brief Activate in @a mask the inactive values of @a tree that differ from its background:
/// they are data too. Leaves and internal nodes are searched on all threads.
void
addOffValues(openvdb::BoolTree& mask, const openvdb::FloatTree& tree)
{
    using Tree = openvdb::FloatTree;
    using Leaf = Tree::LeafNodeType;
    using Upper = Tree::RootNodeType::ChildNodeType;
    using Lower = Upper::ChildNodeType;
    const float background = tree.background();

    std::vector<const Leaf*> leaves;
    leaves.reserve(tree.leafCount());
    tree.getNodes(leaves);
    std::vector<Leaf::NodeMaskType> off(leaves.size());
    parallelFor(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
            const float* v = leaves[n]->buffer().data();
            for (auto it = leaves[n]->getValueMask().beginOff(); it; ++it) {
                if (v[it.pos()] != background) off[n].setOn(it.pos());
            }
        }
    });
    for (std::size_t n = 0; n < leaves.size(); ++n) {
        if (off[n].isOff()) continue;
        auto* leaf = mask.touchLeaf(leaves[n]->origin());
        for (auto it = off[n].beginOn(); it; ++it) leaf->setValueOn(it.pos(), true);
    }

    std::vector<const Lower*> lowers;
    std::vector<const Upper*> uppers;
    tree.getNodes(lowers);
    tree.getNodes(uppers);
    std::vector<openvdb::CoordBBox> tiles = offValueTiles(lowers, background);
    for (const auto& box : offValueTiles(uppers, background)) tiles.push_back(box);
    for (const auto& box : offValueTiles(std::vector<const Tree::RootNodeType*>{&tree.root()}, background)) {
        tiles.push_back(box);
    }
    for (const auto& box : tiles) mask.fill(box, true, true);
}

} // namespace

SpanTopology::SpanTopology(const openvdb::FloatGrid& density, SamplerKind sampler)
    : SpanTopology(std::vector<const openvdb::FloatGrid*>{&density}, sampler)
{
}

SpanTopology::SpanTopology(const std::vector<const openvdb::FloatGrid*>& grids, SamplerKind sampler)
    : mSampler(sampler)
{
    auto mask = std::make_shared<openvdb::BoolTree>(false);
    for (const openvdb::FloatGrid* grid : grids) {
        // Active values, as a boolean topology copy.
        mask->topologyUnion(openvdb::BoolTree(grid->tree(), false, true, openvdb::TopologyCopy()));

        addOffValues(*mask, grid->tree());
    }

    if (filterRadius(sampler) > 0) {
        struct Tile {
            openvdb::CoordBBox box;
            int level;
        };
        std::vector<Tile> tiles;
        auto iter = mask->cbeginValueOn();
        iter.setMaxDepth(openvdb::BoolTree::ValueOnCIter::LEAF_DEPTH - 1);  // tiles, not every voxel
        for (; iter; ++iter) {
            openvdb::CoordBBox box;
            iter.getBoundingBox(box);
            tiles.push_back(Tile{box, int(iter.getLevel())});
        }
        // Voxels: all 26 neighbours, since a diagonal ray can enter a cell through a corner.
        openvdb::tools::dilateActiveValues(*mask, filterRadius(sampler), openvdb::tools::NN_FACE_EDGE_VERTEX,
                                           openvdb::tools::IGNORE_TILES);
        MaskAccessor acc(*mask);
        for (const Tile& tile : tiles) addTileApron(*mask, acc, tile.box, tile.level);
    }

    mMask = openvdb::BoolGrid::create(mask);
    // Why a unit transform: the walk runs on index rays, and VolumeRayIntersector refuses
    // non-uniform voxels only because of world rays, which zeta never gives it.
    mMask->setTransform(openvdb::math::Transform::createLinearTransform(1.0));
    if (!mMask->tree().empty()) {
        mIntersector = std::make_unique<Intersector>(*mMask, /*dilation=*/0);
        mOccupancy.emplace(mMask->tree(), mIntersector->bbox());
    }
}

std::size_t
SpanTopology::memoryBytes() const
{
    return mMask->memUsage() + (mOccupancy ? mOccupancy->memoryBytes() : 0) + (mIntersector ? sizeof(Intersector) : 0);
}

} // namespace zeta
