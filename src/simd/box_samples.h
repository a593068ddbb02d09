#pragma once
/// @file box_samples.h
/// @brief OpenVDB's BoxSampler at points of one ray over the leaf bricks, 8 (AVX-512) or 4
/// (AVX2) at a time, bit for bit: the vdb_render model's primary samples. Plain data, so the
/// kernels' translation units include nothing else.

#include "simd/brick_run.h"

namespace zeta {

/// The points eye + dir t[i], i in [0, n), of one ray (index space).
struct BoxSamplePoints {
    BrickTable table;
    double eye[3];
    double dir[3];
    const double* t;
    int n;
};

/// @brief BoxSampler's values at the points, into @a d in order; returns how many were
/// taken: all, or those before the first group of lanes one of which has no filled brick in
/// the table (the caller samples that group through the scalar stencils, then goes on).
using SampleBoxPoints = int (*)(const BoxSamplePoints& points, double* d);

/// The AVX2 (4 lanes) and AVX-512 (8 lanes) forms; call only where the CPU has them (simd_level.h).
int sampleBoxPointsAvx2(const BoxSamplePoints& points, double* d);
int sampleBoxPointsAvx512(const BoxSamplePoints& points, double* d);

} // namespace zeta
