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

enum class Quadrature { Riemann, Max };
enum class ZetaMode { Table, Exact };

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
