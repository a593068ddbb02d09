#pragma once
/// @file shadow_rays.h
/// @brief vdb_render's shadow rays toward a directional light, marched 8 (AVX-512) or 4 (AVX2)
/// at a time over the leaf bricks: plain data, so the kernels' translation units include
/// nothing else.
///
/// Each lane holds one ray and steps its own lattice k = k0, k0 + 1, ... while k h <= t1; a
/// lane whose ray ends (or passes the depth limit) waits for the group's last ray, and then
/// every lane takes the next ray of the list, so that a group's rays (consecutive lit samples)
/// cross the same bricks (on smoke1 the lanes hold a ray in their lattice 88% of the
/// iterations). Per ray the kernel sums, in lattice order,
/// d h / (1 + k h gain) over the samples whose density d (BoxSampler's float arithmetic on
/// the brick's corners) reaches the cutoff, and only at lattice points whose block is
/// occupied (a leaf or an active tile): what Tracer::shadowTransmittance sums one ray at a
/// time, bit for bit.

#include "simd/brick_run.h"

#include <cstdint>

namespace zeta {

/// One shadow ray: from @a eye (index space) along the light's direction, samples k0, k0 + 1,
/// ... while k h <= t1.
struct ShadowRay {
    double eye[3];
    double k0;  ///< ceil(t0 / h), as a double (the lattice index is a double in the scalar loop)
    double t1;  ///< the last time a sample may take (the bbox exit, or the light column's)
};

/// What every ray of a march shares.
struct ShadowLight {
    /// The bricks of a LeafBricks made without extra blocks, so that an entry other than
    /// kEmptyBlock is a block the tree occupies: kEmptyBlock's lattice points are passed
    /// over, other negative entries (and points outside the table) go to the caller.
    BrickTable table;
    double dir[3];  ///< the rays' direction (index space)
    double h;       ///< shadow step (index units)
    double gain;    ///< depth d h / (1 + t gain): vdb_render's fake multiple scattering
    double cutoff;  ///< samples thinner than this are dropped
    double limit;   ///< a ray stops after the sample that takes its depth past this
};

/// @brief The lanes' state between calls of a march: the caller sets it up with
/// startShadowLanes, samples the lanes a call leaves blocked, and calls again.
struct ShadowLanes {
    static constexpr int kLanes = kMaxBrickRunLanes;
    double eye[3][kLanes];
    double k[kLanes];      ///< the lane's next lattice index
    double t1[kLanes];
    double depth[kLanes];  ///< the lane's ray's depth so far
    int ray[kLanes];       ///< the ray a lane marches, or -1 (idle)
    int next = 0;          ///< the first ray no lane has taken
    /// Lanes (a bit each) whose sample k the kernel could not take (its brick not filled, a
    /// tile block read through the tree, outside the table): the caller adds that sample to
    /// the lane's depth, if any, then steps k.
    unsigned blocked = 0;
    std::int64_t samples = 0;  ///< occupied lattice points sampled by the kernel
};

/// All lanes idle, no ray taken.
inline void
startShadowLanes(ShadowLanes& lanes)
{
    for (int l = 0; l < ShadowLanes::kLanes; ++l) lanes.ray[l] = -1;
    lanes.next = 0;
    lanes.blocked = 0;
    lanes.samples = 0;
}

/// @brief March @a rays [0, count) into @a depth, each ray's sum; returns when every ray is
/// done (lanes.blocked == 0) or some lanes are blocked (then sample them and call again).
using MarchShadowRays = void (*)(const ShadowLight& light, const ShadowRay* rays, int count, double* depth,
                                 ShadowLanes& lanes);

/// The AVX2 (4 lanes) and AVX-512 (8 lanes) forms; call only where the CPU has them (simd_level.h).
void marchShadowRaysAvx2(const ShadowLight& light, const ShadowRay* rays, int count, double* depth, ShadowLanes& lanes);
void marchShadowRaysAvx512(const ShadowLight& light, const ShadowRay* rays, int count, double* depth,
                           ShadowLanes& lanes);

} // namespace zeta
