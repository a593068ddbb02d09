#include "vdb/leaf_occupancy.h"

#include <algorithm>

namespace zeta {

template <typename TreeT>
LeafOccupancy::LeafOccupancy(const TreeT& tree, const openvdb::CoordBBox& box)
{
    if (box.empty()) return;
    // The box's blocks (a bit each is set only for these), and the regions holding them.
    const openvdb::Coord lo(box.min().x() >> kLog2Dim, box.min().y() >> kLog2Dim, box.min().z() >> kLog2Dim);
    const openvdb::Coord hi(box.max().x() >> kLog2Dim, box.max().y() >> kLog2Dim, box.max().z() >> kLog2Dim);
    mMin = openvdb::Coord(box.min().x() >> kLog2Region, box.min().y() >> kLog2Region, box.min().z() >> kLog2Region);
    mMax = openvdb::Coord((box.max().x() >> kLog2Region) + 1, (box.max().y() >> kLog2Region) + 1,
                          (box.max().z() >> kLog2Region) + 1);
    mDim = mMax - mMin;
    const std::uint64_t words = std::uint64_t(mDim.x()) * std::uint64_t(mDim.y()) * std::uint64_t(mDim.z());
    if (words > kMaxBlocks >> (3 * kLog2WordDim)) return;
    mWords.assign(words, 0);

    auto inside = [&](const openvdb::Coord& b) {
        return b.x() >= lo.x() && b.y() >= lo.y() && b.z() >= lo.z() && b.x() <= hi.x() && b.y() <= hi.y() &&
               b.z() <= hi.z();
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
        const openvdb::Coord a(std::max(tile.min().x() >> kLog2Dim, lo.x()), std::max(tile.min().y() >> kLog2Dim, lo.y()),
                               std::max(tile.min().z() >> kLog2Dim, lo.z()));
        const openvdb::Coord b(std::min(tile.max().x() >> kLog2Dim, hi.x()), std::min(tile.max().y() >> kLog2Dim, hi.y()),
                               std::min(tile.max().z() >> kLog2Dim, hi.z()));
        for (int x = a.x(); x <= b.x(); ++x) {
            for (int y = a.y(); y <= b.y(); ++y) {
                for (int z = a.z(); z <= b.z(); ++z) set(openvdb::Coord(x, y, z));
            }
        }
    }

    // The super regions: a bit for each region with a set block.
    constexpr int kShift = kLog2Super - kLog2Region;
    mSuperMin = openvdb::Coord(mMin.x() >> kShift, mMin.y() >> kShift, mMin.z() >> kShift);
    mSuperMax = openvdb::Coord(((mMax.x() - 1) >> kShift) + 1, ((mMax.y() - 1) >> kShift) + 1, ((mMax.z() - 1) >> kShift) + 1);
    mSuperDim = mSuperMax - mSuperMin;
    mSuper.assign(std::uint64_t(mSuperDim.x()) * std::uint64_t(mSuperDim.y()) * std::uint64_t(mSuperDim.z()), 0);
    for (int x = mMin.x(); x < mMax.x(); ++x) {
        for (int y = mMin.y(); y < mMax.y(); ++y) {
            for (int z = mMin.z(); z < mMax.z(); ++z) {
                if (mWords[wordOf(openvdb::Coord(x << kLog2Region, y << kLog2Region, z << kLog2Region))] == 0) continue;
                const int bit = (x & kWordMask) << (2 * kLog2WordDim) | (y & kWordMask) << kLog2WordDim | (z & kWordMask);
                mSuper[superOf(openvdb::Coord(x >> kShift, y >> kShift, z >> kShift))] |= std::uint64_t(1) << bit;
            }
        }
    }
}

template LeafOccupancy::LeafOccupancy(const openvdb::FloatTree&, const openvdb::CoordBBox&);
template LeafOccupancy::LeafOccupancy(const openvdb::MaskTree&, const openvdb::CoordBBox&);

} // namespace zeta
