#include "vdb/majorant_grid.h"

#include "core/parallel_for.h"

#include <openvdb/tree/LeafManager.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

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

    // Leaves: the largest of their values over the cubes their voxels reach.
    std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
    density.getNodes(leaves);
    parallelFor(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n) {
            if (mBlock == kLeafCube) {
                raiseByLeaf(*leaves[n], sigmaPerDensity, backgroundRate);
                continue;
            }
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
                const int q[3] = {x, y, z};
                raiseCube(q, rate);
            }
        }
    }
}

void
MajorantGrid::raiseByLeaf(const openvdb::FloatTree::LeafNodeType& leaf, double sigmaPerDensity, float backgroundRate)
{
    // What of the leaf each of the 27 cubes around its own reads, per axis: the cube below
    // (offset -1) covers the leaf's first two voxels, its own cube all eight, the cube above
    // (+1) its last voxel; M[a][b][c] is the largest value over those ranges.
    constexpr int kDim = openvdb::FloatTree::LeafNodeType::DIM;
    float M[3][3][3];
    for (auto& plane : M) {
        for (auto& row : plane) {
            for (float& m : row) m = -std::numeric_limits<float>::infinity();
        }
    }
    const auto parts = [](int x, int out[2]) {
        int n = 0;
        if (x <= 1) out[n++] = 0;
        if (x == kDim - 1) out[n++] = 2;
        return n;
    };
    const float* v = leaf.buffer().data();
    for (int x = 0; x < kDim; ++x) {
        int px[3] = {1};
        const int nx = 1 + parts(x, px + 1);
        for (int y = 0; y < kDim; ++y) {
            int py[3] = {1};
            const int ny = 1 + parts(y, py + 1);
            for (int z = 0; z < kDim; ++z) {
                int pz[3] = {1};
                const int nz = 1 + parts(z, pz + 1);
                const float value = v[(x * kDim + y) * kDim + z];
                for (int a = 0; a < nx; ++a) {
                    for (int b = 0; b < ny; ++b) {
                        for (int c = 0; c < nz; ++c) {
                            float& m = M[px[a]][py[b]][pz[c]];
                            m = std::max(m, value);
                        }
                    }
                }
            }
        }
    }
    // Part 0 (the first voxels) is what the cube below reads: cube offset -1, and so on.
    const openvdb::Coord& o = leaf.origin();
    const int cube[3] = {floorDiv(o[0], kLeafCube), floorDiv(o[1], kLeafCube), floorDiv(o[2], kLeafCube)};
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            for (int c = 0; c < 3; ++c) {
                const float rate = float(sigmaPerDensity * std::max(0.0, double(M[a][b][c])) * (1.0 + kRateMargin));
                if (!(rate > backgroundRate)) continue;
                const int q[3] = {cube[0] + a - 1 - mFirst[0], cube[1] + b - 1 - mFirst[1], cube[2] + c - 1 - mFirst[2]};
                if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= mDims[0] || q[1] >= mDims[1] || q[2] >= mDims[2]) continue;
                raiseCube(q, rate);
            }
        }
    }
}

void
MajorantGrid::raiseCube(const int q[3], float rate)
{
    // Why atomic: leaves are raised in parallel, and neighbours share cubes.
    std::atomic_ref<float> r(mRates[(std::size_t(q[0]) * mDims[1] + std::size_t(q[1])) * mDims[2] + std::size_t(q[2])]);
    float old = r.load(std::memory_order_relaxed);
    while (old < rate && !r.compare_exchange_weak(old, rate, std::memory_order_relaxed)) {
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
