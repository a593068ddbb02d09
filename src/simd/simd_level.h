#pragma once
/// @file simd_level.h
/// @brief Which SIMD forms this CPU runs, and the kernels of each.

#include "simd/box_samples.h"
#include "simd/brick_run.h"
#include "simd/emission_run.h"
#include "simd/shadow_rays.h"
#include "zeta/options.h"

namespace zeta {

/// Whether this CPU (and its OS) runs @a mode's instructions; Auto and Off: always.
bool simdSupported(SimdMode mode);

/// @brief @a mode as a render runs it: Auto becomes the widest this CPU has.
/// @throws InputError naming --simd where the CPU lacks the instructions asked for.
SimdMode resolveSimd(SimdMode mode);

/// The brick-run sum of a resolved mode; nullptr for Off (the scalar path).
SumBrickRun sumBrickRunFor(SimdMode resolved);

/// The shadow-ray march of a resolved mode; nullptr for Off (the scalar path).
MarchShadowRays marchShadowRaysFor(SimdMode resolved);

/// The BoxSampler values of a resolved mode; nullptr for Off (the scalar path).
SampleBoxPoints sampleBoxPointsFor(SimdMode resolved);

/// The emitting medium's product/sum of a resolved mode; nullptr for Off (the scalar path).
MarchEmissionRun marchEmissionRunFor(SimdMode resolved);

} // namespace zeta
