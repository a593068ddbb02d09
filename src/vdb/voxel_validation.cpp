#include "vdb/voxel_validation.h"

#include "core/parallel_for.h"

#include <openvdb/tools/ChangeBackground.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace zeta {

namespace {

/// How many bad voxel positions a message quotes.
constexpr std::size_t kMaxExamples = 3;

enum class Badness { None, NaN, Infinite, Negative };

Badness
classify(float v)
{
    if (std::isnan(v)) return Badness::NaN;
    if (std::isinf(v)) return Badness::Infinite;
    if (v < 0.0f) return Badness::Negative;
    return Badness::None;
}

void
count(BadVoxelReport& report, Badness b, std::uint64_t voxels, const openvdb::Coord& where)
{
    switch (b) {
    case Badness::NaN: report.nan += voxels; break;
    case Badness::Infinite: report.infinite += voxels; break;
    case Badness::Negative: report.negative += voxels; break;
    case Badness::None: return;
    }
    if (report.examples.size() < kMaxExamples) report.examples.push_back(where);
}

/// What one part of a grid's values holds; parts merge in order (see merge).
struct ValuePart {
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    openvdb::CoordBBox box;
    BadVoxelReport bad;

    /// Add @a later, a part that comes after this one: its examples follow ours.
    void merge(const ValuePart& later)
    {
        lo = std::min(lo, later.lo);
        hi = std::max(hi, later.hi);
        box.expand(later.box);
        bad.nan += later.bad.nan;
        bad.infinite += later.bad.infinite;
        bad.negative += later.bad.negative;
        for (const openvdb::Coord& c : later.bad.examples) {
            if (bad.examples.size() < kMaxExamples) bad.examples.push_back(c);
        }
    }
};

/// @brief Merge the parts @a scan makes of items [0, n): fixed chunks scanned in parallel,
/// merged in order, so the result does not depend on the threads.
/// @details Why not tbb::parallel_reduce: it copies the values between threads inside TBB,
/// where ThreadSanitizer cannot see the hand-over (Debian's TBB is not instrumented).
template <typename Scan>
ValuePart
reduceParts(std::size_t n, const Scan& scan)
{
    constexpr std::size_t kChunk = 256;
    std::vector<ValuePart> parts((n + kChunk - 1) / kChunk);
    parallelFor(tbb::blocked_range<std::size_t>(0, parts.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c < r.end(); ++c) {
            for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) scan(i, parts[c]);
        }
    });
    ValuePart all;
    for (const ValuePart& part : parts) all.merge(part);
    return all;
}

/// The values of one leaf: its range, the box of its voxels that are active or not
/// background, and its bad voxels.
/// @details Why lanes and masks: the scan reads every voxel of the file, so it runs at memory
/// speed only when the compiler can keep it in vector registers: kLanes running minima and
/// maxima, one flag for any bad voxel (the rare leaf that has one is scanned again, voxel by
/// voxel, for the counts and examples), and a bit per voxel that carries a value, from which
/// the box comes by word operations. voxel i of a leaf is x = i >> 6, y = (i >> 3) & 7, z = i & 7.
void
scanLeaf(const openvdb::FloatTree::LeafNodeType& leaf, float background, ValuePart& part)
{
    using Leaf = openvdb::FloatTree::LeafNodeType;
    static_assert(Leaf::LOG2DIM == 3, "a word of the value mask is one x slice of the leaf");
    constexpr int kLanes = 16, kWords = int(Leaf::SIZE / 64);
    const float* v = leaf.buffer().data();
    float lo[kLanes], hi[kLanes];
    std::fill(lo, lo + kLanes, part.lo);
    std::fill(hi, hi + kLanes, part.hi);
    int bad = 0;
    std::uint64_t carries[kWords], any = 0;
    for (int w = 0; w < kWords; ++w) {
        std::uint64_t bits = 0;
        for (int j = 0; j < 64; j += kLanes) {
            for (int k = 0; k < kLanes; ++k) {
                const float x = v[w * 64 + j + k];
                lo[k] = x < lo[k] ? x : lo[k];
                hi[k] = x > hi[k] ? x : hi[k];
                // A sound voxel is finite and >= 0; NaN fails every compare.
                bad |= !(x >= 0.0f && x <= std::numeric_limits<float>::max());
                bits |= std::uint64_t(x != background) << (j + k);
            }
        }
        carries[w] = bits | leaf.getValueMask().getWord<std::uint64_t>(w);
        any |= carries[w];
    }
    for (int k = 0; k < kLanes; ++k) {
        part.lo = lo[k] < part.lo ? lo[k] : part.lo;
        part.hi = hi[k] > part.hi ? hi[k] : part.hi;
    }
    if (bad) {
        for (openvdb::Index i = 0; i < Leaf::SIZE; ++i) {
            if (!(v[i] >= 0.0f && v[i] <= std::numeric_limits<float>::max())) {
                count(part.bad, classify(v[i]), 1, leaf.offsetToGlobalCoord(i));
            }
        }
    }
    if (any == 0) return;
    // x: the first and last slice with a bit; y: the bytes of all slices together; z: the bits
    // of all their bytes together.
    int x0 = 0, x1 = kWords - 1;
    while (carries[x0] == 0) ++x0;
    while (carries[x1] == 0) --x1;
    std::uint64_t z = any | any >> 32;
    z |= z >> 16;
    z = (z | z >> 8) & 0xffu;
    const int y0 = std::countr_zero(any) >> 3, y1 = (63 - std::countl_zero(any)) >> 3;
    const int z0 = std::countr_zero(z), z1 = 63 - std::countl_zero(z);
    const openvdb::Coord o = leaf.origin();
    part.box.expand(openvdb::CoordBBox(o.offsetBy(x0, y0, z0), o.offsetBy(x1, y1, z1)));
}

/// The tiles of one node (an internal node or the root): values as scanLeaf, each tile
/// counting the voxels it spans. Inactive tiles holding the background are the background
/// itself, reported once by the caller, not as the billions of voxels they span.
template <typename NodeT>
void
scanTiles(const NodeT& node, float background, ValuePart& part)
{
    const Badness backgroundBadness = classify(background);
    for (auto it = node.cbeginValueAll(); it; ++it) {
        const float x = *it;
        const bool on = it.isValueOn();
        part.lo = std::min(part.lo, x);
        part.hi = std::max(part.hi, x);
        const openvdb::CoordBBox box = openvdb::CoordBBox::createCube(it.getCoord(), NodeT::ChildNodeType::DIM);
        const Badness b = classify(x);
        const bool isBackground = !on && b == backgroundBadness && (std::isnan(x) || x == background);
        if (b != Badness::None && !isBackground) count(part.bad, b, box.volume(), it.getCoord());
        if (on || x != background) part.box.expand(box);
    }
}

} // namespace

GridValues
scanValues(const openvdb::FloatGrid& grid)
{
    using Tree = openvdb::FloatTree;
    using Upper = Tree::RootNodeType::ChildNodeType;
    using Lower = Upper::ChildNodeType;
    const Tree& tree = grid.tree();
    const float background = grid.background();

    std::vector<const Tree::LeafNodeType*> leaves;
    std::vector<const Lower*> lowers;
    std::vector<const Upper*> uppers;
    leaves.reserve(tree.leafCount());
    tree.getNodes(leaves);
    tree.getNodes(lowers);
    tree.getNodes(uppers);

    ValuePart all = reduceParts(leaves.size(), [&](std::size_t i, ValuePart& p) { scanLeaf(*leaves[i], background, p); });
    all.merge(reduceParts(lowers.size(), [&](std::size_t i, ValuePart& p) { scanTiles(*lowers[i], background, p); }));
    all.merge(reduceParts(uppers.size(), [&](std::size_t i, ValuePart& p) { scanTiles(*uppers[i], background, p); }));
    ValuePart root;
    scanTiles(tree.root(), background, root);
    all.merge(root);

    GridValues values;
    values.minValue = std::min(all.lo, background);
    values.maxValue = std::max(all.hi, background);
    values.valueVoxels = all.box;
    values.bad = std::move(all.bad);
    values.bad.badBackground = classify(background) != Badness::None;
    return values;
}

std::string
BadVoxelReport::describe() const
{
    std::ostringstream os;
    const char* sep = "";
    if (nan) { os << sep << nan << " NaN"; sep = ", "; }
    if (infinite) { os << sep << infinite << " infinite"; sep = ", "; }
    if (negative) { os << sep << negative << " negative"; sep = ", "; }
    os << (total() == 1 ? " voxel" : " voxels");
    if (!examples.empty()) {
        os << ", e.g. at index";
        for (const auto& c : examples) os << " [" << c.x() << "," << c.y() << "," << c.z() << "]";
    }
    if (badBackground) os << " (and a bad background value)";
    return os.str();
}

BadVoxelReport
validateVoxels(openvdb::FloatGrid& grid, BadVoxelPolicy policy)
{
    BadVoxelReport report;
    const bool sanitize = policy == BadVoxelPolicy::Sanitize;

    // Every stored value: leaf voxels (active or not) and tiles at every level. Inactive
    // tiles holding the background are the background itself, reported once below, not
    // as the billions of voxels the internal nodes' empty tiles span.
    const float background = grid.background();
    const Badness backgroundBadness = classify(background);
    for (auto iter = grid.tree().beginValueAll(); iter; ++iter) {
        const Badness b = classify(*iter);
        if (b == Badness::None) continue;
        const bool isBackground = !iter.isValueOn() && iter.isTileValue() && b == backgroundBadness &&
                                  (std::isnan(*iter) || *iter == background);
        if (!isBackground) count(report, b, iter.getVoxelCount(), iter.getCoord());
        if (sanitize) iter.setValue(0.0f);
    }

    // The background fills all space outside the tree's nodes.
    if (backgroundBadness != Badness::None) {
        report.badBackground = true;
        if (sanitize) openvdb::tools::changeBackground(grid.tree(), 0.0f);
    }
    return report;
}

} // namespace zeta
