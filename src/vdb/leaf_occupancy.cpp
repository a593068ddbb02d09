#include "vdb/leaf_occupancy.h"

#include "vdb/active_blocks.h"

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

    // Every block a leaf or an active tile covers, inside the box.
    forEachActiveBlock(tree, [&](const openvdb::CoordBBox& block) {
        const openvdb::Coord a(std::max(block.min().x() >> kLog2Dim, lo.x()),
                               std::max(block.min().y() >> kLog2Dim, lo.y()),
                               std::max(block.min().z() >> kLog2Dim, lo.z()));
        const openvdb::Coord b(std::min(block.max().x() >> kLog2Dim, hi.x()),
                               std::min(block.max().y() >> kLog2Dim, hi.y()),
                               std::min(block.max().z() >> kLog2Dim, hi.z()));
        for (int x = a.x(); x <= b.x(); ++x) {
            for (int y = a.y(); y <= b.y(); ++y) {
                for (int z = a.z(); z <= b.z(); ++z) set(openvdb::Coord(x, y, z));
            }
        }
    });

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
