#include "vdb/majorant_grid.h"

#include "core/parallel_for.h"

#include <openvdb/tree/LeafManager.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace zeta {

namespace {

/// @brief How much a rate exceeds sigma times the largest value it bounds, relative.
/// @details What it guards: the rate is a float, rounded to nearest from the double product,
/// and a trilinear blend in double may exceed its largest corner by an ulp; without it a
/// nearest sample of smoke1 came out 1 float ulp above its cube's rate.
constexpr double kRateMargin = 1e-6;

int
floorDiv(int a, int b)
{
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

} // namespace

MajorantGrid::MajorantGrid(const openvdb::FloatTree& density, double sigmaPerDensity, const openvdb::BBoxd& box,
                           const openvdb::FloatTree* emitting, double emissionFloor, bool emitsEverywhere)
{
    if (box.empty()) return;
    const openvdb::Coord lo = openvdb::Coord::floor(box.min()), hi = openvdb::Coord::floor(box.max()).offsetBy(1);
    // The smallest cube whose grid over the box fits the cap.
    for (;; mBlock *= 2) {
        std::size_t cubes = 1;
        for (int a = 0; a < 3; ++a) {
            mFirst[a] = floorDiv(lo[a], mBlock);
            mDims[a] = floorDiv(hi[a], mBlock) - mFirst[a] + 1;
            cubes *= std::size_t(mDims[a]);
        }
        if (cubes <= kMaxCubes) break;
    }
    const auto sigma = [&](double value) { return float(sigmaPerDensity * std::max(0.0, value) * (1.0 + kRateMargin)); };
    const float backgroundRate = sigma(density.background());
    mRates.assign(std::size_t(mDims[0]) * mDims[1] * mDims[2], backgroundRate);

    // Leaves: the largest of their values, over the cubes their voxels reach.
    std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
    density.getNodes(leaves);
    parallelFor(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
            // Why the buffer's array: LeafNode::getValue checks for delayed loading per value.
            const float* v = leaves[n]->buffer().data();
            const float top = *std::max_element(v, v + openvdb::FloatTree::LeafNodeType::SIZE);
            const openvdb::Coord o = leaves[n]->origin();
            if (sigma(top) > backgroundRate) raise(o, o.offsetBy(7), sigma(top));
        }
    });
    // Tiles of every level above the leaves, active or not (samplers read both).
    auto tiles = density.cbeginValueAll();
    tiles.setMaxDepth(tiles.getLeafDepth() - 1);
    for (; tiles; ++tiles) {
        const float rate = sigma(*tiles);
        if (!(rate > backgroundRate)) continue;
        openvdb::CoordBBox b;
        tiles.getBoundingBox(b);
        raise(b.min(), b.max(), rate);
    }
    if (!emitting || !(emissionFloor > 0.0)) return;
    // Where the medium may emit, tentative collisions must come at least at the floor's rate.
    const float floor = float(emissionFloor);
    if (emitsEverywhere) {
        for (float& r : mRates) r = std::max(r, floor);
        return;
    }
    for (auto leaf = emitting->cbeginLeaf(); leaf; ++leaf) raise(leaf->origin(), leaf->origin().offsetBy(7), floor);
    auto fieldTiles = emitting->cbeginValueAll();
    fieldTiles.setMaxDepth(fieldTiles.getLeafDepth() - 1);
    for (; fieldTiles; ++fieldTiles) {
        if (*fieldTiles == emitting->background()) continue;
        openvdb::CoordBBox b;
        fieldTiles.getBoundingBox(b);
        raise(b.min(), b.max(), floor);
    }
}

void
MajorantGrid::raise(const openvdb::Coord& lo, const openvdb::Coord& hi, float rate)
{
    // Cube q covers voxels [qB - 1, qB + B + 1]: those meeting [lo, hi] run from
    // floor((lo - 2) / B) to floor((hi + 1) / B).
    int q0[3], q1[3];
    for (int a = 0; a < 3; ++a) {
        q0[a] = std::max(floorDiv(lo[a] - 2, mBlock) - mFirst[a], 0);
        q1[a] = std::min(floorDiv(hi[a] + 1, mBlock) - mFirst[a], mDims[a] - 1);
        if (q0[a] > q1[a]) return;
    }
    for (int x = q0[0]; x <= q1[0]; ++x) {
        for (int y = q0[1]; y <= q1[1]; ++y) {
            for (int z = q0[2]; z <= q1[2]; ++z) {
                // Why atomic: leaves are raised in parallel, and neighbours share cubes.
                std::atomic_ref<float> r(mRates[(std::size_t(x) * mDims[1] + std::size_t(y)) * mDims[2] + std::size_t(z)]);
                float old = r.load(std::memory_order_relaxed);
                while (old < rate && !r.compare_exchange_weak(old, rate, std::memory_order_relaxed)) {
                }
            }
        }
    }
}

MajorantView
MajorantGrid::view() const
{
    MajorantView v;
    if (mRates.empty()) return v;
    v.blockSize = double(mBlock);
    for (int a = 0; a < 3; ++a) {
        v.origin[a] = double(mFirst[a]) * mBlock;
        v.dims[a] = mDims[a];
    }
    v.rates = mRates.data();
    return v;
}

} // namespace zeta
