#pragma once
/// @file delta_tracking.h
/// @brief Unbiased free-flight sampling and transmittance estimation against majorants:
/// delta tracking (Woodcock et al. 1965) and ratio tracking (Novak et al. 2014).
///
/// Both draw tentative collisions as a Poisson process of the majorant's rate along the ray,
/// cube by cube of the majorant grid (majorants.h), so empty cubes cost a DDA step and dense
/// ones are bounded tightly. Index rays o + t d with d the index image of a unit world
/// direction: t is world distance, rates are per world unit.

#include "core/hot_inline.h"
#include "core/majorants.h"
#include "integrate/path_random.h"

#include <cmath>

namespace zeta {

/// An exponential optical distance: the gap to the next tentative collision, in units of
/// the rate. Why log(1 - u) and not log1p(-u): u is a multiple of 2^-53 in [0, 1), so 1 - u is
/// exact and in (0, 1], the log finite, and log is the faster of the two (10% of a render in log1p).
ZETA_HOT_INLINE double
exponentialDistance(PathRandom& rng)
{
    return -std::log(1.0 - rng.uniform());
}

/// Where a free flight ended: at a real collision at t, or past tMax (escaped).
struct FreeFlight {
    bool collided = false;
    double t = 0.0;
};

/// @brief The tentative collisions along o + t d for t in (0, tMax]: a Poisson process of the
/// majorants' rate, cube by cube, each a call collide(t, rate); a call that returns true
/// stops the walk. Returns whether one did.
/// @details Why the gap carries across cubes: an exponential distance in units of the rate is
/// memoryless, so what is left of it at a cube's end is the next cube's at its own rate.
template <typename CollideF>
ZETA_HOT_INLINE bool
forEachTentativeCollision(const MajorantView& m, const openvdb::Vec3d& o, const openvdb::Vec3d& d, double tMax,
                          PathRandom& rng, CollideF&& collide)
{
    double u = exponentialDistance(rng);
    return walkMajorants(m, o, d, 0.0, tMax, [&](double ta, double tb, double rate) {
        if (!(rate > 0.0)) return false;
        for (double t = ta;;) {
            const double tn = t + u / rate;
            if (tn >= tb) {
                u -= (tb - t) * rate;
                return false;
            }
            t = tn;
            if (collide(t, rate)) return true;
            u = exponentialDistance(rng);
        }
    });
}

/// @brief Delta tracking along o + t d for t in (0, tMax]: at each tentative collision t,
/// @a tentative(t, rate) returns the extinction there (and may score what the collision
/// estimator scores: f(t) / rate sums to the integral of T f over the flight in expectation);
/// the collision is real with probability sigma_t / rate. Unbiased wherever the rates bound
/// sigma_t.
template <typename TentativeF>
ZETA_HOT_INLINE FreeFlight
deltaTrack(const MajorantView& m, const openvdb::Vec3d& o, const openvdb::Vec3d& d, double tMax, PathRandom& rng,
           TentativeF&& tentative)
{
    FreeFlight flight{false, tMax};
    forEachTentativeCollision(m, o, d, tMax, rng, [&](double t, double rate) {
        const double sigmaT = tentative(t, rate);
        if (!(rng.uniform() * rate < sigmaT)) return false;
        flight = {true, t};
        return true;
    });
    return flight;
}

/// @brief Ratio tracking along o + t d for t in (0, tMax]: an unbiased estimate of the
/// transmittance, the product of 1 - sigma_t / rate over the tentative collisions, where
/// @a sigmaAt(t, rate) gives the extinction (the rate beside it, for the majorant check).
/// @details Why the roulette: once the estimate falls below kRouletteTransmittance the ray
/// survives with probability T / kRouletteTransmittance and carries that value on, so a
/// shadow ray through a thick cloud stops early in expectation without bias.
template <typename SigmaF>
ZETA_HOT_INLINE double
ratioTrack(const MajorantView& m, const openvdb::Vec3d& o, const openvdb::Vec3d& d, double tMax, PathRandom& rng,
           SigmaF&& sigmaAt)
{
    constexpr double kRouletteTransmittance = 0.1;
    double T = 1.0;
    forEachTentativeCollision(m, o, d, tMax, rng, [&](double t, double rate) {
        T *= 1.0 - sigmaAt(t, rate) / rate;
        if (T >= kRouletteTransmittance) return false;
        if (rng.uniform() * kRouletteTransmittance >= T) {
            T = 0.0;
            return true;
        }
        T = kRouletteTransmittance;
        return false;
    });
    return T;
}

} // namespace zeta
