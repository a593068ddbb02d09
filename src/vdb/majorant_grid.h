#pragma once
/// @file majorant_grid.h
/// @brief The majorants of a density grid for delta and ratio tracking: the largest
/// extinction any sample can read in each cube of voxels, from the tree's leaves and tiles.

#include "core/majorants.h"

#include <openvdb/openvdb.h>

#include <cstddef>
#include <vector>

namespace zeta {

/// @brief A dense grid of cubes of 8 * 2^k voxels over a support box, each holding sigma times
/// the largest density a nearest or trilinear sample in the cube can read, or the emission
/// floor where the medium may emit; what MajorantView reads.
/// @details A sample at p reads the voxels floor(p) + {0, 1} (trilinear's corners; nearest's
/// voxel is one of them), and voxel values sit at integer points, so a cube covering
/// p in [qB, qB + B) needs the maximum over voxels [qB, qB + B]; each cube takes it over
/// [qB - 1, qB + B + 1], one voxel more on every side, so that a sample the walk's rounding
/// places in the neighbouring cube is still bounded. Leaves give the maximum of their values
/// (inactive ones too: samplers read them) over each cube's cover, tiles of any level their
/// value, the rest the background. Why a dense grid and not the tree: a ray's walk is then a DDA over an array,
/// and the cube grows (8, 16, 32 ... voxels) until the grid holds at most kMaxCubes cubes.
class MajorantGrid {
public:
    /// The most cubes the grid holds (16 MiB of rates).
    static constexpr std::size_t kMaxCubes = std::size_t(1) << 22;

    /// @param density the density tree (index space)
    /// @param sigmaPerDensity extinction per unit density, per world unit (>= 0)
    /// @param box the support box rays are clipped to, index space
    /// @param emitting a tree whose leaves and non-background tiles may emit (nullptr: none)
    /// @param emissionFloor the rate a cube that may emit takes at least, per world unit
    /// @param emitsEverywhere the field's background emits: every cube takes the floor
    MajorantGrid(const openvdb::FloatTree& density, double sigmaPerDensity, const openvdb::BBoxd& box,
                 const openvdb::FloatTree* emitting = nullptr, double emissionFloor = 0.0,
                 bool emitsEverywhere = false);

    MajorantView view() const;
    std::size_t memoryBytes() const { return mRates.size() * sizeof(float); }
    int blockSize() const { return mBlock; }

private:
    /// Cubes of one leaf's size: each leaf's values are then bounded cube by cube (raiseByLeaf).
    static constexpr int kLeafCube = 8;

    /// Raise the cubes whose cover meets voxels [lo, hi] to at least @a rate.
    void raise(const openvdb::Coord& lo, const openvdb::Coord& hi, float rate);
    /// @brief Cubes of kLeafCube voxels: raise the leaf's cube and its 26 neighbours each by
    /// the largest value of the leaf's voxels its cover holds (all of them for its own cube,
    /// one or two layers for a neighbour), not by the leaf's largest.
    /// @details Why: a neighbour's cover holds a voxel or two of the leaf, and a dense core in
    /// the leaf's middle raised 27 cubes. On smoke_lit.json (160x120, 64 paths) the tighter
    /// bound took the free flights' samples from 16.0 M to 6.0 M, the shadow rays' from 35.0 M
    /// to 14.0 M, and the integration from 1.17 s to 0.57 s.
    void raiseByLeaf(const openvdb::FloatTree::LeafNodeType& leaf, double sigmaPerDensity, float backgroundRate);
    /// Raise cube @a q (grid coordinates, inside) to at least @a rate, atomically.
    void raiseCube(const int q[3], float rate);

    int mBlock = 8;
    openvdb::Coord mFirst{0};  ///< cube coordinates of cube (0, 0, 0)
    int mDims[3] = {0, 0, 0};
    std::vector<float> mRates;
};

} // namespace zeta
