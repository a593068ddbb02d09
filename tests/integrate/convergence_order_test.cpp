/// Observed convergence orders of the rules, fitted from a step sweep on analytic rays.
/// Left-sampled riemann is first order, midpoint second, linear second (and exact on a
/// linear ramp), max first; the exact cell rule equals the closed form to rounding.

#include "integrate/cell_march.h"
#include "integrate/linear_march.h"
#include "integrate/ray_march.h"
#include "support/march_ray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace zeta {
namespace convergence_order_test {

using openvdb::Vec3d;

/// The tolerance on a fitted order.
constexpr double kOrderTolerance = 0.2;
/// Closed-form agreement of the rules that are exact for their field, in double.
constexpr double kExactTolerance = 1e-9;
/// Length of the analytic rays, world units (index direction (1,0,0): t is x).
constexpr double kLength = 1.0;

EmissionAbsorption
medium()
{
    EmissionAbsorption m;
    m.minTransmittance = 0.0;
    return m;
}

RayLattice
lattice(double dt, double offset)
{
    return RayLattice{Vec3d(0.0), Vec3d(1.0, 0.0, 0.0), kLength, dt, offset};
}

/// A smooth, non-polynomial density along the ray and its integral over [0, kLength].
double
smoothDensity(const Vec3d& p)
{
    return 1.0 + 0.8 * std::sin(3.0 * p[0]);
}
const double kSmoothIntegral = 1.0 + 0.8 * (1.0 - std::cos(3.0)) / 3.0;

/// Least-squares slope of log(error) against log(step): the observed order.
double
fittedOrder(const std::vector<double>& steps, const std::vector<double>& errors)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(steps.size());
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const double x = std::log(steps[i]), y = std::log(errors[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Errors of a rule's transmittance (or colour) against the closed form, over a step sweep.
struct Sweep {
    std::vector<double> steps, errors;
};

Sweep
sweep(const std::function<double(double dt)>& error)
{
    Sweep s;
    for (double dt = kLength / 8.0; dt >= kLength / 256.0; dt *= 0.5) {
        s.steps.push_back(dt);
        s.errors.push_back(error(dt));
    }
    return s;
}

template <typename RuleT>
RayResult
point(double dt, double offset)
{
    return marchRay<RuleT>(lattice(dt, offset), WholeRay(kLength), smoothDensity, ExactZeta{}, medium());
}

TEST(ConvergenceOrder, LeftSampledRiemannIsFirstOrder)
{
    const double T = std::exp(-kSmoothIntegral);
    const Sweep s = sweep([&](double dt) { return std::abs(point<RiemannRule>(dt, 0.0).T - T); });
    EXPECT_NEAR(fittedOrder(s.steps, s.errors), 1.0, kOrderTolerance);
}

TEST(ConvergenceOrder, MidpointRiemannIsSecondOrder)
{
    const double T = std::exp(-kSmoothIntegral);
    const Sweep s = sweep([&](double dt) { return std::abs(point<RiemannRule>(dt, 0.5).T - T); });
    EXPECT_NEAR(fittedOrder(s.steps, s.errors), 2.0, kOrderTolerance);
}

TEST(ConvergenceOrder, MaxIsFirstOrderInColour)
{
    // Constant L = 1: the exact colour is 1 - T; Max's g = L tau dt errs at first order.
    const double C = -std::expm1(-kSmoothIntegral);
    const Sweep s = sweep([&](double dt) { return std::abs(point<MaxRule>(dt, 0.5).C[0] - C); });
    EXPECT_NEAR(fittedOrder(s.steps, s.errors), 1.0, kOrderTolerance);
}

TEST(ConvergenceOrder, LinearIsSecondOrder)
{
    const double T = std::exp(-kSmoothIntegral);
    const Sweep s = sweep([&](double dt) {
        return std::abs(marchRayLinear(lattice(dt, 0.5), WholeRay(kLength), smoothDensity, ExactZeta{}, medium()).T - T);
    });
    EXPECT_NEAR(fittedOrder(s.steps, s.errors), 2.0, kOrderTolerance);
}

/// The ramp's table: depths up to kRampTableDepth in kRampTableSize intervals, so that phi's
/// interpolation error, at most h^2/24 relative per step, summed over the ray's optical
/// depth (< 2), stays below kRampTableTolerance: the rule, not the table, is under test.
constexpr double kRampTableDepth = 8.0;
constexpr int kRampTableSize = 1 << 16;
constexpr double kRampTableTolerance = 1e-8;

TEST(ConvergenceOrder, LinearIsExactOnALinearRamp)
{
    const double a = 0.3, b = 2.5;
    const auto ramp = [&](const Vec3d& p) { return a + b * p[0]; };
    const double T = std::exp(-(a * kLength + 0.5 * b * kLength * kLength));
    for (const double dt : {0.3, 0.125, 0.07}) {
        for (const double offset : {0.0, 0.25, 0.5, 0.9}) {
            for (const bool table : {false, true}) {
                const OpticalTable optics(kRampTableDepth, kRampTableSize);
                const RayResult r = table ? marchRayLinear(lattice(dt, offset), WholeRay(kLength), ramp,
                                                           TableZeta{&optics}, medium())
                                          : marchRayLinear(lattice(dt, offset), WholeRay(kLength), ramp, ExactZeta{},
                                                           medium());
                // The table's interpolation error bounds the table mode; exact exp is exact.
                const double tolerance = table ? kRampTableTolerance : kExactTolerance;
                EXPECT_NEAR(r.T / T, 1.0, tolerance) << "dt " << dt << " offset " << offset << " table " << table;
                EXPECT_NEAR(r.C[0], 1.0 - T, tolerance);
            }
        }
    }
}

TEST(ConvergenceOrder, ExactCellRuleEqualsTheClosedFormOnAnObliqueRay)
{
    // Density constant on each x-slab of nearest cells [i - 1/2, i + 1/2): along any ray the
    // optical depth is sum_i v_i * (length of the ray in slab i) = sum_i v_i / |dir_x| for
    // the slabs it crosses whole.
    const auto v = [](int i) { return 0.05 + 0.03 * ((i * 7) % 5); };
    const auto density = [&](const Vec3d& p) { return v(int(std::floor(p[0] + 0.5))); };
    const Vec3d dir = Vec3d(0.6, -0.3, 0.2);
    const int first = 2, last = 40;  // slabs crossed whole
    const double tEnd = double(last - first + 1) / dir[0];
    RayLattice ray{Vec3d(first - 0.5, 0.123, -7.77), dir, tEnd, 0.0, 0.5};
    double tau = 0.0;
    for (int i = first; i <= last; ++i) tau += v(i) / dir[0];
    const RayResult r = marchRayCells(ray, WholeRay(tEnd), density, medium());
    EXPECT_NEAR(r.T / std::exp(-tau), 1.0, kExactTolerance);
    EXPECT_NEAR(r.alpha, -std::expm1(-tau), kExactTolerance);
    EXPECT_GE(r.samples, std::uint64_t(last - first + 1)) << "one crossing per x-slab at least";
}

TEST(ConvergenceOrder, LinearIsExactForLinearSourceInAHomogeneousMedium)
{
    // Constant tau, L linear from L_f at the entry to L_b at the exit: Moreland's closed form
    // I = L_f (1 - Psi) + L_b (Psi - zeta), Psi = (1 - zeta) / (tau D), for any step.
    const double rho = 1.7, Lf = 0.2, Lb = 3.0;
    const auto density = [&](const Vec3d&) { return rho; };
    const auto source = [&](const Vec3d& p) { return Vec3d(Lf + (Lb - Lf) * p[0] / kLength); };
    const double x = rho * kLength, zeta = std::exp(-x), psi = -std::expm1(-x) / x;
    const double C = Lf * (1.0 - psi) + Lb * (psi - zeta);
    for (const double dt : {0.3, 0.125, 0.01}) {
        for (const double offset : {0.0, 0.5, 0.75}) {
            const RayResult r = marchRayLinear(lattice(dt, offset), WholeRay(kLength), density, source, ExactZeta{},
                                               medium());
            // Every segment's linear source lies on the one line, so the sum is exact.
            EXPECT_NEAR(r.C[0] / C, 1.0, kExactTolerance) << "dt " << dt << " offset " << offset;
            EXPECT_NEAR(r.T / zeta, 1.0, kExactTolerance);
        }
    }
}

TEST(ConvergenceOrder, LinearSourceWeightsKeepRelativePrecisionForTinyDepths)
{
    // A nearly transparent ray: C = L_f x/2 + L_b x/2 to first order, never 0 or noise.
    for (const double rho : {1e-12, 1e-9, 1e-5}) {
        const auto density = [&](const Vec3d&) { return rho; };
        const auto source = [&](const Vec3d& p) { return Vec3d(1.0 + p[0]); };  // L_f 1, L_b 2
        const RayResult r = marchRayLinear(lattice(0.25, 0.5), WholeRay(kLength), density, source, ExactZeta{},
                                           medium());
        // 1 - Psi to second order is exact to rounding at these depths.
        const double x = rho * kLength, nearWeight = x * (0.5 - x / 6.0);
        const double C = 1.0 * nearWeight + 2.0 * (-std::expm1(-x) - nearWeight);
        EXPECT_NEAR(r.C[0] / C, 1.0, kExactTolerance) << "rho " << rho;
    }
}

} // namespace convergence_order_test
} // namespace zeta
