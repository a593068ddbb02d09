#pragma once
/// @file quadrature.h
/// @brief The source term g of one step of the discrete volume rendering integral.
///
/// Front to back, with T the transmittance so far:
///     C += T * g_i;   T *= zeta_i;   zeta_i = exp(-x_i),  x_i = tau_i * dt.
/// The rules differ only in g_i for a source L_i constant over the step.

#include "integrate/optical_table.h"

#include <cmath>

namespace zeta {

/// The rules, all over the same span walk and sample lattice:
/// - Riemann: point samples, g = L (1 - zeta) (the default);
/// - Max: point samples, g = L tau dt (Max 1995), for comparison;
/// - Exact: nearest sampler only; voxel by voxel with the ray's exact length in each cell,
///   so the piecewise-constant integral is exact and has no step;
/// - Linear: tau linear between consecutive samples (trapezoid optical depth per segment).
enum class Quadrature { Riemann, Max, Exact, Linear };
enum class ZetaMode { Table, Exact };

/// The CLI's name of a rule: "riemann", "max", "exact", "linear".
inline const char*
quadratureName(Quadrature q)
{
    switch (q) {
    case Quadrature::Riemann: return "riemann";
    case Quadrature::Max: return "max";
    case Quadrature::Exact: return "exact";
    case Quadrature::Linear: return "linear";
    }
    return "?";
}
/// g = L * (1 - zeta): the exact integral of L * tau * exp(-tau s) over a homogeneous step
/// (Moreland's form). Bounded by L however thick the step.
struct RiemannRule {
    static double weight(double /*x*/, double oneMinusZeta) { return oneMinusZeta; }
};

/// g = L * tau * dt (Max 1995): first order in dt; exceeds L when tau*dt > 1.
struct MaxRule {
    static double weight(double x, double /*oneMinusZeta*/) { return x; }
};

/// 1 - zeta and zeta by an exact exp per sample.
struct ExactZeta {
    double oneMinusZeta(double x) const { return -std::expm1(-x); }
    double zeta(double x, double /*oneMinusZeta*/) const { return std::exp(-x); }
};

/// 1 - zeta from the table (zeta itself is then 1 - that, formed in double).
struct TableZeta {
    const OpticalTable* table;
    double oneMinusZeta(double x) const { return table->oneMinusZeta(x); }
    double zeta(double /*x*/, double oneMinusZeta) const { return 1.0 - oneMinusZeta; }
};

} // namespace zeta
