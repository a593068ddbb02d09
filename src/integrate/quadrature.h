#pragma once
/// @file quadrature.h
/// @brief The source term g of one step of the discrete volume rendering integral.
///
/// Front to back, with T the transmittance so far:
///     C += T * g_i;   T *= zeta_i;   zeta_i = exp(-x_i),  x_i = tau_i * dt.
/// The rules differ only in g_i for a source L_i constant over the step.

#include "integrate/optical_table.h"
#include "zeta/options.h"

#include <cmath>
#include <numbers>

namespace zeta {

/// g = L * (1 - zeta): the exact integral of L * tau * exp(-tau s) over a homogeneous step
/// (Moreland's form). Bounded by L however thick the step.
/// For an emission coefficient j (radiance per world unit, not per unit extinction) the
/// same step gives g = j * dt * phi(x) = j * dt * (1 - zeta) / x, which stays finite where
/// the medium is thin or empty (phi(0) = 1).
struct RiemannRule {
    static double weight(double /*x*/, double oneMinusZeta) { return oneMinusZeta; }
    static double emissionWeight(double x, double oneMinusZeta, double dt)
    {
        return x > 0.0 ? dt * (oneMinusZeta / x) : dt;
    }
};

/// g = L * tau * dt (Max 1995): first order in dt; exceeds L when tau*dt > 1.
/// For an emission coefficient j it is g = j * dt.
struct MaxRule {
    static double weight(double x, double /*oneMinusZeta*/) { return x; }
    static double emissionWeight(double /*x*/, double /*oneMinusZeta*/, double dt) { return dt; }
};

/// 1 - zeta and zeta by an exact exp per sample.
struct ExactZeta {
    /// Where zeta = 1/2: below it 1 - zeta is the small one, above it zeta.
    static constexpr double kHalfDepth = std::numbers::ln2;

    double oneMinusZeta(double x) const { return -std::expm1(-x); }
    double zeta(double x, double /*oneMinusZeta*/) const { return std::exp(-x); }

    /// @brief Both at once, with one transcendental: the smaller of the two from expm1 or
    /// exp, the larger (>= 1/2) as 1 minus it, which keeps its relative precision there.
    void step(double x, double& oneMinusZeta, double& zeta) const
    {
        if (x < kHalfDepth) {
            oneMinusZeta = -std::expm1(-x);
            zeta = 1.0 - oneMinusZeta;
        } else {
            zeta = std::exp(-x);
            oneMinusZeta = 1.0 - zeta;
        }
    }
};

/// @brief 1 - zeta from the table for thin steps (zeta itself is then 1 - that, formed in
/// double); steps of depth thickStepDepth or more by exp, as ExactZeta.
/// @details Why thick steps leave the table: 1 - (1 - zeta) keeps zeta's relative precision
/// only while zeta >= 1/2. Past that it cancels (T 0.75% off after 16 steps of depth 10, and
/// 0 for e^-40 once 1 - zeta rounds to 1), and the table's chord, which lies above the
/// convex phi, takes 1 - zeta past 1: a negative zeta and T (from depth 18.7 with 4096
/// intervals, 4 with 16). Each thick step at least halves T: few come before early termination.
/// Why the threshold is a member: exact() sets it to 0, so every step takes ExactZeta's exp
/// and the renderer needs one kernel per rule, not one per zeta mode.
/// step() is what the march calls: one table lookup or one transcendental per step.
struct TableZeta {
    /// Where zeta = 1/2.
    static constexpr double kThickStepDepth = ExactZeta::kHalfDepth;
    const OpticalTable* table;
    double thickStepDepth = kThickStepDepth;

    /// Every step by exp: the arithmetic of ExactZeta, bit for bit.
    static TableZeta exact() { return TableZeta{nullptr, 0.0}; }

    double oneMinusZeta(double x) const
    {
        return x < thickStepDepth ? table->oneMinusZeta(x) : -std::expm1(-x);
    }
    double zeta(double x, double oneMinusZeta) const
    {
        return x < thickStepDepth ? 1.0 - oneMinusZeta : std::exp(-x);
    }

    /// Both at once: the table's for thin steps, ExactZeta::step's (one exp) for thick ones.
    ZETA_HOT_INLINE void step(double x, double& oneMinusZeta, double& zeta) const
    {
        if (x < thickStepDepth) {
            oneMinusZeta = table->oneMinusZeta(x);
            zeta = 1.0 - oneMinusZeta;
        } else {
            ExactZeta{}.step(x, oneMinusZeta, zeta);
        }
    }
};

} // namespace zeta
