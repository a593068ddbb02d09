#pragma once
/// @file brick_run.h
/// @brief A run of one ray's lattice samples whose trilinear cells all lie in one leaf brick,
/// as the SIMD kernels take it: plain data, so their translation units (compiled for AVX2 or
/// AVX-512) include nothing else.

#include <cstdint>

namespace zeta {

/// @brief Samples k0 .. k0 + n - 1 of a ray, at p_k = origin + dir * (k + offset) * dt, all with
/// the lower corner of their cell in the brick's block.
struct BrickRun {
    const float* brick;     ///< the block's 9^3 values, x slowest (LeafBricks)
    double origin[3];       ///< the ray at t = 0, relative to the block's origin (index space)
    double dir[3];          ///< index-space image of the unit world direction
    double dt, offset;      ///< the lattice: world step, offset of the sample in a step
    std::int64_t k0;        ///< first lattice index
    int n;                  ///< samples, >= 1
};

/// @brief The trilinear densities of @a run's samples summed in order, stopping after the first
/// sample at which the sum exceeds @a limit; @a taken is the samples summed.
using SumBrickRun = double (*)(const BrickRun& run, double limit, int& taken);

/// The AVX2 (4 lanes) and AVX-512 (8 lanes) forms; call only where the CPU has them (simd_level.h).
double sumBrickRunAvx2(const BrickRun& run, double limit, int& taken);
double sumBrickRunAvx512(const BrickRun& run, double limit, int& taken);

} // namespace zeta
