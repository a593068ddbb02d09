#pragma once
/// @file brick_run.h
/// @brief A run of one ray's lattice samples over the leaf bricks, as the SIMD kernels take
/// it: plain data, so their translation units (compiled for AVX2 or AVX-512) include nothing
/// else.

#include <cstdint>

namespace zeta {

/// Table entry of a block that holds no leaf, no active tile and no brick.
constexpr std::int32_t kEmptyBlock = -2;

/// @brief The bricks as the SIMD kernels find them: a dense table over the blocks of the
/// bricks' bounding box, each entry the number of its block's brick once it is filled (a
/// uniform tile block's: a brick of its one value), else negative: kEmptyBlock, or -1 (not
/// filled yet, or a tile block whose stencils read its neighbours: the caller's scalar
/// stencils read it, and fill the brick).
struct BrickTable {
    const std::int32_t* entries;  ///< ((bx - origin.x) dim.y + by - origin.y) dim.z + bz - origin.z
    const float* bricks;          ///< brick n at bricks + n * 729 (LeafBricks layout, x slowest)
    int origin[3];                ///< the table's first block, in blocks (index >> 3)
    int dim[3];                   ///< its size in blocks
};

/// @brief Samples k0 .. k0 + n - 1 of a ray, at p_k = entry + dir * (k + offset) * dt.
struct BrickRun {
    BrickTable table;
    double entry[3];        ///< the ray at t = 0 (index space)
    double dir[3];          ///< index-space image of the unit world direction
    double dt, offset;      ///< the lattice: world step, offset of the sample in a step
    std::int64_t k0;        ///< first lattice index
    int n;                  ///< samples, >= 1
};

/// @brief What a SIMD sum did: the sum of the first @a taken samples' trilinear densities, in
/// order; it stops after the first sample that takes it past the limit, or (blocked) before
/// a group of samples one of which reads a block without a filled brick.
struct BrickRunSum {
    double sum = 0.0;
    int taken = 0;
    bool blocked = false;
};

/// The SIMD sum of a run; @a limit bounds the sum.
using SumBrickRun = BrickRunSum (*)(const BrickRun& run, double limit);

/// The most samples one BrickRun holds (its count is an int); longer spans take several.
constexpr std::int64_t kMaxBrickRunSamples = std::int64_t(1) << 30;

/// The samples a SIMD sum takes at once at most, past which a blocked group ends.
constexpr int kMaxBrickRunLanes = 8;

/// The AVX2 (4 lanes) and AVX-512 (8 lanes) forms; call only where the CPU has them (simd_level.h).
BrickRunSum sumBrickRunAvx2(const BrickRun& run, double limit);
BrickRunSum sumBrickRunAvx512(const BrickRun& run, double limit);

} // namespace zeta
