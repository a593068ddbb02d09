#include "vdb/span_topology.h"

#include "core/parallel_for.h"

#include <malloc.h>

#include <openvdb/tools/Morphology.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace zeta {

namespace {

/// Registered with the mask: each fill clears it.
using MaskAccessor = openvdb::tree::ValueAccessor<openvdb::MaskTree>;

/// The edge of a tile at @a level of the mask tree (0: a voxel, 1: a leaf block, 2, 3: the
/// internal nodes' tiles), in voxels.
int
tileDim(int level)
{
    using Upper = openvdb::MaskTree::RootNodeType::ChildNodeType;
    using Lower = Upper::ChildNodeType;
    constexpr int dims[] = {1, int(Lower::ChildNodeType::DIM), int(Lower::DIM), int(Upper::DIM)};
    return dims[level];
}

/// The level of the node that holds voxel @a c's value, -1 if the root's background does.
int
valueLevel(const MaskAccessor& acc, const openvdb::Coord& c)
{
    const int depth = acc.getValueDepth(c);
    return depth < 0 ? -1 : int(openvdb::MaskTree::RootNodeType::LEVEL) - depth;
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
addTileApron(openvdb::MaskTree& mask, MaskAccessor& acc, const openvdb::CoordBBox& tile, int level)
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

/// @brief The inactive voxels of @a leaf whose value is not @a background.
/// @details Why a word at a time and not the mask's off iterator: every voxel is compared,
/// branch-free (the compiler vectorizes the compares), and packed into mask words eight at a
/// time; the iterator took a branch per inactive voxel (smoke1's 3,117 leaves: 0.7 ms of a
/// 2.7 ms setup on 2 threads).
openvdb::FloatTree::LeafNodeType::NodeMaskType
offValues(const openvdb::FloatTree::LeafNodeType& leaf, float background)
{
    using Mask = openvdb::FloatTree::LeafNodeType::NodeMaskType;
    using Word = Mask::Word;
    constexpr int kBits = 8 * int(sizeof(Word));
    const float* v = leaf.buffer().data();
    const Mask& active = leaf.getValueMask();
    // Byte b of eight 0/1 bytes times this lands in bit 56 + b, with no carries.
    constexpr std::uint64_t kGatherBits = 0x0102040810204080ull;
    Mask off;
    for (openvdb::Index w = 0; w < Mask::WORD_COUNT; ++w) {
        std::uint8_t differs[kBits];
        for (int b = 0; b < kBits; ++b) differs[b] = v[w * kBits + b] != background;
        Word bits = 0;
        for (int byte = 0; byte < kBits / 8; ++byte) {
            std::uint64_t eight;
            std::memcpy(&eight, differs + 8 * byte, sizeof eight);
            bits |= Word((eight * kGatherBits) >> 56) << (8 * byte);
        }
        off.template getWord<Word>(w) = bits & ~active.template getWord<Word>(w);
    }
    return off;
}

/// @brief Activate in @a mask the inactive values of @a tree that differ from its background:
/// they are data too. Leaves and internal nodes are searched on all threads.
void
addOffValues(openvdb::MaskTree& mask, const openvdb::FloatTree& tree)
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
        for (std::size_t n = r.begin(); n < r.end(); ++n) off[n] = offValues(*leaves[n], background);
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

/// Every value-carrying voxel and tile of @a grids: their active values, and their inactive
/// values other than the background.
std::shared_ptr<openvdb::MaskTree>
valueMask(const std::vector<const openvdb::FloatGrid*>& grids)
{
    // Active values, as a boolean topology copy. Why the first grid's copy is the mask, not a
    // union into an empty one: the union would hold a second copy of it at once.
    auto mask = grids.empty()
                    ? std::make_shared<openvdb::MaskTree>(false)
                    : std::make_shared<openvdb::MaskTree>(grids[0]->tree(), false, true, openvdb::TopologyCopy());
    for (std::size_t g = 0; g < grids.size(); ++g) {
        const openvdb::FloatTree& tree = grids[g]->tree();
        if (g > 0) mask->topologyUnion(openvdb::MaskTree(tree, false, true, openvdb::TopologyCopy()));
        addOffValues(*mask, tree);
    }
    return mask;
}

/// A tile of the mask, before its apron is added.
struct MaskTile {
    openvdb::CoordBBox box;
    int level;
};

std::vector<MaskTile>
tilesOf(const openvdb::MaskTree& mask)
{
    std::vector<MaskTile> tiles;
    auto iter = mask.cbeginValueOn();
    iter.setMaxDepth(openvdb::MaskTree::ValueOnCIter::LEAF_DEPTH - 1);  // tiles, not every voxel
    for (; iter; ++iter) {
        openvdb::CoordBBox box;
        iter.getBoundingBox(box);
        tiles.push_back(MaskTile{box, int(iter.getLevel())});
    }
    return tiles;
}

/// @brief The leaf blocks beside a leaf that a one-voxel apron of its active voxels reaches,
/// as bits n = (dx+1) + 3(dy+1) + 9(dz+1) for the neighbour (dx, dy, dz), itself (13) included.
/// @details A leaf's mask is eight 64-bit words, one per x, bit 8y + z: the -x face is word
/// 0, the +x face word 7, the -y face bits 0-7 of each word, and so on.
std::uint32_t
reachedBlocks(const openvdb::MaskTree::LeafNodeType::NodeMaskType& voxels)
{
    using Word = openvdb::Index64;
    Word any = 0;
    for (openvdb::Index w = 0; w < 8; ++w) any |= voxels.getWord<Word>(w);
    const Word xWord[3] = {voxels.getWord<Word>(0), any, voxels.getWord<Word>(7)};
    constexpr Word kAll = ~Word(0);
    constexpr Word yBits[3] = {Word(0xff), kAll, Word(0xff) << 56};
    constexpr Word zBits[3] = {Word(0x0101010101010101), kAll, Word(0x8080808080808080)};
    std::uint32_t reached = 0;
    for (int dz = 0; dz < 3; ++dz) {
        for (int dy = 0; dy < 3; ++dy) {
            for (int dx = 0; dx < 3; ++dx) {
                if (xWord[dx] & yBits[dy] & zBits[dz]) reached |= 1u << (dx + 3 * dy + 9 * dz);
            }
        }
    }
    return reached;
}

/// @brief Add to @a mask, as leaves, the blocks a one-voxel apron of its leaves' voxels reaches
/// in all 26 directions (a diagonal ray can enter a cell through a corner), where no leaf or
/// active tile holds them yet.
/// @details The walk resolves spans to leaf blocks, so the mask's leaves, not their voxels,
/// are what it reads: the leaves of OpenVDB's voxel dilation, found from each leaf's faces,
/// edges and corners (on all threads), without dilating every voxel.
void
addBlockApron(openvdb::MaskTree& mask)
{
    using Leaf = openvdb::MaskTree::LeafNodeType;
    std::vector<const Leaf*> leaves;
    leaves.reserve(mask.leafCount());
    mask.getNodes(leaves);
    std::vector<std::uint32_t> reached(leaves.size());
    parallelFor(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) reached[n] = reachedBlocks(leaves[n]->getValueMask());
    });
    std::vector<openvdb::Coord> origins(leaves.size());
    for (std::size_t n = 0; n < leaves.size(); ++n) origins[n] = leaves[n]->origin();
    constexpr int kDim = int(Leaf::DIM);
    auto neighbour = [&](std::size_t n, int k) {
        return origins[n].offsetBy((k % 3 - 1) * kDim, ((k / 3) % 3 - 1) * kDim, (k / 9 - 1) * kDim);
    };
    // Of those, the blocks no leaf or active tile holds yet: probed on all threads (the mask
    // is only read here), then made leaves on one (two leaves may reach the same block).
    parallelFor(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        openvdb::tree::ValueAccessor<const openvdb::MaskTree> acc(mask);
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
            std::uint32_t missing = 0;
            for (std::uint32_t bits = reached[n]; bits; bits &= bits - 1) {
                const openvdb::Coord block = neighbour(n, __builtin_ctz(bits));
                if (!acc.probeConstLeaf(block) && !acc.isValueOn(block)) missing |= bits & -bits;
            }
            reached[n] = missing;
        }
    });
    MaskAccessor acc(mask);
    for (std::size_t n = 0; n < origins.size(); ++n) {
        for (std::uint32_t bits = reached[n]; bits; bits &= bits - 1) {
            const openvdb::Coord block = neighbour(n, __builtin_ctz(bits));
            if (!acc.probeConstLeaf(block)) acc.touchLeaf(block)->setValuesOn();
        }
    }
}

/// @brief Every leaf block and tile of @a mask grown by @a voxels in each direction, filled as
/// whole blocks: the reach of a moving medium's samples.
void
growBy(openvdb::MaskTree& mask, int voxels)
{
    std::vector<openvdb::CoordBBox> boxes;
    for (auto leaf = mask.cbeginLeaf(); leaf; ++leaf) boxes.push_back(leaf->getNodeBoundingBox());
    for (const MaskTile& tile : tilesOf(mask)) boxes.push_back(tile.box);
    constexpr int kBlock = int(openvdb::MaskTree::LeafNodeType::DIM);
    for (openvdb::CoordBBox box : boxes) {
        box.expand(voxels);
        // Out to whole blocks: the walk resolves spans to leaves.
        const openvdb::Coord lo = box.min() & ~(kBlock - 1), hi = (box.max() & ~(kBlock - 1)).offsetBy(kBlock - 1);
        mask.fill(openvdb::CoordBBox(lo, hi), true, true);
    }
}

/// The mask for @a sampler: the value mask with, for trilinear, the apron of its voxels
/// (as leaf blocks if @a blocks, else as voxels) and of its tiles.
std::shared_ptr<openvdb::MaskTree>
spanMask(const std::vector<const openvdb::FloatGrid*>& grids, SamplerKind sampler, bool blocks)
{
    auto mask = valueMask(grids);
    if (filterRadius(sampler) == 0) return mask;
    const std::vector<MaskTile> tiles = tilesOf(*mask);
    if (blocks) {
        addBlockApron(*mask);
    } else {
        openvdb::tools::dilateActiveValues(*mask, filterRadius(sampler), openvdb::tools::NN_FACE_EDGE_VERTEX,
                                           openvdb::tools::IGNORE_TILES);
    }
    MaskAccessor acc(*mask);
    for (const MaskTile& tile : tiles) addTileApron(*mask, acc, tile.box, tile.level);
    return mask;
}

} // namespace

SpanTopology::SpanTopology(const openvdb::FloatGrid& density, SamplerKind sampler)
    : SpanTopology(std::vector<const openvdb::FloatGrid*>{&density}, sampler)
{
}

SpanTopology::SpanTopology(const std::vector<const openvdb::FloatGrid*>& grids, SamplerKind sampler, double reach)
    : mSampler(sampler), mGrids(grids)
{
    static_assert(filterRadius(SamplerKind::Trilinear) == 1, "the block apron reaches one voxel past a leaf");
    auto mask = spanMask(grids, sampler, /*blocks=*/true);
    if (reach > 0.0) growBy(*mask, int(std::ceil(reach)));
    mMask = openvdb::MaskGrid::create(mask);
    // Why a unit transform: the walk runs on index rays, and VolumeRayIntersector refuses
    // non-uniform voxels only because of world rays, which zeta never gives it.
    mMask->setTransform(openvdb::math::Transform::createLinearTransform(1.0));
    mMaskBytes = mMask->memUsage();
    mEmpty = mMask->tree().empty();
    if (!mEmpty) {
        mBox = intersectorBox(mMask->tree());
        mOccupancy.emplace(mMask->tree(), mBox);
        if (!mOccupancy->valid()) mIntersector = std::make_unique<Intersector>(*mMask, /*dilation=*/0);
    }
}

openvdb::BoolTree
SpanTopology::voxelMask() const
{
    return openvdb::BoolTree(*spanMask(mGrids, mSampler, /*blocks=*/false), false, true, openvdb::TopologyCopy());
}

void
SpanTopology::dropMask()
{
    if (!occupancy() || !mMask) return;
    mMask.reset();
    // Why trim: the tree's hundreds of thousands of small nodes go back to malloc, which
    // would keep their pages; given back to the system, the image buffers allocated next do
    // not add to the process's peak (the 241 MB cloud at 1920x1080: 529 -> 501 MiB). Why not
    // below kTrimMaskBytes: the trim walks the whole heap (0.4 ms of smoke1's 2.7 ms setup,
    // for a 0.6 MiB mask), and a mask that small cannot move the peak.
    if (mMaskBytes >= kTrimMaskBytes) ::malloc_trim(0);
}

std::size_t
SpanTopology::memoryBytes() const
{
    return mMaskBytes + (mOccupancy ? mOccupancy->memoryBytes() : 0) +
           (mIntersector ? sizeof(Intersector) + mMaskBytes : 0);
}

} // namespace zeta
