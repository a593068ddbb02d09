#include "vdb/leaf_occupancy.h"

#include <algorithm>

namespace zeta {

template <typename TreeT>
LeafOccupancy::LeafOccupancy(const TreeT& tree, const openvdb::CoordBBox& box)
{
    if (box.empty()) return;
    mMin = openvdb::Coord(box.min().x() >> kLog2Dim, box.min().y() >> kLog2Dim, box.min().z() >> kLog2Dim);
    mMax = openvdb::Coord((box.max().x() >> kLog2Dim) + 1, (box.max().y() >> kLog2Dim) + 1,
                          (box.max().z() >> kLog2Dim) + 1);
    mDim = mMax - mMin;
    const std::uint64_t blocks = std::uint64_t(mDim.x()) * std::uint64_t(mDim.y()) * std::uint64_t(mDim.z());
    if (blocks > kMaxBlocks) return;
    mBits.assign((blocks + 63) / 64, 0);

    auto inside = [&](const openvdb::Coord& b) {
        return b.x() >= mMin.x() && b.y() >= mMin.y() && b.z() >= mMin.z() && b.x() < mMax.x() && b.y() < mMax.y() &&
               b.z() < mMax.z();
    };
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        const openvdb::Coord o = leaf->origin();
        const openvdb::Coord b(o.x() >> kLog2Dim, o.y() >> kLog2Dim, o.z() >> kLog2Dim);
        if (inside(b)) set(b);
    }
    // Tiles only: the iterator stops above the leaves, which are set above.
    auto it = tree.cbeginValueOn();
    it.setMaxDepth(TreeT::ValueOnCIter::LEAF_DEPTH - 1);
    for (; it; ++it) {
        openvdb::CoordBBox tile;
        it.getBoundingBox(tile);
        // The tile's blocks inside the box.
        const openvdb::Coord lo(std::max(tile.min().x() >> kLog2Dim, mMin.x()), std::max(tile.min().y() >> kLog2Dim, mMin.y()),
                                std::max(tile.min().z() >> kLog2Dim, mMin.z()));
        const openvdb::Coord hi(std::min(tile.max().x() >> kLog2Dim, mMax.x() - 1),
                                std::min(tile.max().y() >> kLog2Dim, mMax.y() - 1),
                                std::min(tile.max().z() >> kLog2Dim, mMax.z() - 1));
        for (int x = lo.x(); x <= hi.x(); ++x) {
            for (int y = lo.y(); y <= hi.y(); ++y) {
                for (int z = lo.z(); z <= hi.z(); ++z) set(openvdb::Coord(x, y, z));
            }
        }
    }
}

template LeafOccupancy::LeafOccupancy(const openvdb::FloatTree&, const openvdb::CoordBBox&);
template LeafOccupancy::LeafOccupancy(const openvdb::MaskTree&, const openvdb::CoordBBox&);

} // namespace zeta
