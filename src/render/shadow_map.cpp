#include "render/shadow_map.h"

#include "core/parallel_for.h"
#include "render/render_budget.h"
#include "vdb/active_blocks.h"
#include "zeta/error.h"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <new>
#include <sstream>

#include <sys/mman.h>

namespace zeta {

namespace {

/// floor(n / d) for d > 0, negative n included.
int
floorDiv(int n, int d)
{
    return n >= 0 ? n / d : -((-n + d - 1) / d);
}

/// How far past a mask block's box (index units) a sample may still ask for its D: the nearest
/// rule's half voxel, rounded up to a whole one.
constexpr double kSampleReach = 1.0;

/// Largest lattice coordinate the block arithmetic takes (int nodes, with room to spare).
constexpr double kMaxLatticeCoordinate = double(1 << 30);

/// The blocks of lattice whose cells an index box reaches: per axis [lo, hi], taking in the
/// block before each, whose apron holds the box's first nodes (a line of the sweep on that
/// apron must see the density there too).
/// @throws InputError for a box whose lattice coordinates pass kMaxLatticeCoordinate (a grid
/// far from the origin at a fine step)
std::array<int, 6>
blocksOfBox(const ShadowMap& map, const openvdb::BBoxd& box)
{
    openvdb::Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int k = 0; k < 8; ++k) {
        const openvdb::Vec3d corner((k & 1) ? box.max().x() : box.min().x(), (k & 2) ? box.max().y() : box.min().y(),
                                    (k & 4) ? box.max().z() : box.min().z());
        const openvdb::Vec3d q = map.latticeOf(corner);
        lo = openvdb::math::minComponent(lo, q);
        hi = openvdb::math::maxComponent(hi, q);
    }
    for (int a = 0; a < 3; ++a) {
        if (!(std::abs(lo[a]) < kMaxLatticeCoordinate && std::abs(hi[a]) < kMaxLatticeCoordinate)) {
            throw InputError("--shadows map: the volume lies too far from the index origin for a map at this step; "
                             "use a coarser --step or --shadows exact");
        }
    }
    std::array<int, 6> r;
    for (int a = 0; a < 3; ++a) {
        r[a] = floorDiv(int(std::floor(lo[a])) - 1, ShadowMap::kBlockNodes);
        r[a + 3] = floorDiv(int(std::floor(hi[a])) + 1, ShadowMap::kBlockNodes);
    }
    return r;
}

/// The boxes (index space, widened by kSampleReach) of the mask's leaves and active tiles.
std::vector<openvdb::BBoxd>
maskBoxes(const openvdb::MaskTree& mask)
{
    std::vector<openvdb::BBoxd> boxes;
    boxes.reserve(mask.leafCount());
    const auto widened = [](const openvdb::CoordBBox& b) {
        return openvdb::BBoxd(b.min().asVec3d() - openvdb::Vec3d(kSampleReach),
                              b.max().asVec3d() + openvdb::Vec3d(1.0 + kSampleReach));
    };
    forEachActiveBlock(mask, [&](const openvdb::CoordBBox& b) { boxes.push_back(widened(b)); });
    return boxes;
}

} // namespace

void
ShadowMap::FreeValues::operator()(float* p) const
{
    std::free(p);
}

std::unique_ptr<float[], ShadowMap::FreeValues>
ShadowMap::allocateValues(std::size_t count)
{
    constexpr std::size_t kHugePage = std::size_t(2) << 20;
    const std::size_t bytes = (count * sizeof(float) + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, bytes);
    if (!p) throw std::bad_alloc();
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without huge pages it works the same
    return std::unique_ptr<float[], FreeValues>(static_cast<float*>(p));
}

ShadowMap::ShadowMap(const openvdb::Vec3d& toLightIndex, double across, double along)
    : mAcross(across), mAlong(along), mInvAcross(1.0 / across), mInvAlong(1.0 / along),
      mWorldAlong(along / toLightIndex.length())
{
    mW = toLightIndex / toLightIndex.length();
    // u: w crossed with the index axis least along it; v completes the right-handed frame.
    openvdb::Vec3d axis(0.0);
    const openvdb::Vec3d a(std::abs(mW[0]), std::abs(mW[1]), std::abs(mW[2]));
    axis[a[0] <= a[1] && a[0] <= a[2] ? 0 : (a[1] <= a[2] ? 1 : 2)] = 1.0;
    mU = mW.cross(axis);
    mU.normalize();
    mV = mW.cross(mU);
}

std::unique_ptr<ShadowMap>
makeShadowMap(const SpanTopology& topology, const openvdb::Vec3d& toLightIndex, double across, double along)
{
    auto map = std::make_unique<ShadowMap>(toLightIndex, across, along);
    ShadowMap& m = *map;
    constexpr int N = ShadowMap::kBlockNodes;
    m.mOccupancy = topology.occupancy();
    m.mSampler = topology.sampler();

    // The blocks each box of the mask reaches, and the table's box around them all.
    const std::vector<openvdb::BBoxd> boxes = maskBoxes(topology.mask().tree());
    std::vector<std::array<int, 6>> reach(boxes.size());
    parallelFor(tbb::blocked_range<std::size_t>(0, boxes.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) reach[i] = blocksOfBox(m, boxes[i]);
    });
    openvdb::Vec3i lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
    for (const auto& r : reach) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], r[a]);
            hi[a] = std::max(hi[a], r[a + 3]);
        }
    }
    if (reach.empty()) return map;
    m.mBlockMin = lo;
    m.mBlockDim = hi - lo + openvdb::Vec3i(1);
    const double tableBlocks = double(m.mBlockDim[0]) * m.mBlockDim[1] * m.mBlockDim[2];
    const double memory = double(machineMemoryBytes());
    const auto tooLarge = [&](double bytes) {
        std::ostringstream os;
        os.precision(3);
        os << "--shadows map: the map toward a light would take " << bytes / double(1ull << 30)
           << " GiB with nodes " << across << " voxels apart, more than half this machine's memory; use a coarser"
           << " --step or --shadows exact";
        return InputError(os.str());
    };
    if (tableBlocks * sizeof(std::int32_t) > memory / 2 || tableBlocks >= double(std::numeric_limits<std::int32_t>::max())) {
        throw tooLarge(tableBlocks * sizeof(std::int32_t));
    }

    // Mark the blocks, then give each a slot, column by column, in order along w.
    m.mSlots.assign(std::size_t(tableBlocks), -1);
    for (const auto& r : reach) {
        for (int a = r[0]; a <= r[3]; ++a) {
            for (int b = r[1]; b <= r[4]; ++b) {
                std::int32_t* line = &m.mSlots[m.tableIndex(a, b, r[2])];
                std::fill(line, line + (r[5] - r[2] + 1), 0);
            }
        }
    }
    std::int32_t stored = 0;
    for (std::int32_t& slot : m.mSlots) {
        if (slot == 0) slot = stored++;
    }
    const double bytes = double(stored) * ShadowMap::kBlockValues * sizeof(float);
    if (bytes > memory / 2) throw tooLarge(bytes);
    m.mValueCount = std::size_t(stored) * ShadowMap::kBlockValues;
    m.mValues = ShadowMap::allocateValues(m.mValueCount);
    for (int a = 0; a < 3; ++a) {
        m.mNodeMin[a] = double(lo[a]) * N;
        m.mNodeEnd[a] = double(hi[a] + 1) * N;
    }

    // Per column: its blocks, and its state (no column swept yet).
    const std::size_t columns = std::size_t(m.mBlockDim[0]) * std::size_t(m.mBlockDim[1]);
    m.mColumnBlocks.assign(columns, 0);
    for (std::size_t column = 0; column < columns; ++column) {
        const std::int32_t* line = &m.mSlots[column * std::size_t(m.mBlockDim[2])];
        const auto stores = [](std::int32_t slot) { return slot >= 0; };
        m.mColumnBlocks[column] = std::int32_t(std::count_if(line, line + m.mBlockDim[2], stores));
    }
    m.mColumns = std::make_unique<std::atomic<std::uint8_t>[]>(columns);
    for (std::size_t column = 0; column < columns; ++column) {
        m.mColumns[column].store(ShadowMap::kUnswept, std::memory_order_relaxed);
    }
    return map;
}

} // namespace zeta
