/// integrateDepth against integrateRay's product/sum over the same lattices: a constant source
/// telescopes to L (1 - T), so both give the same T, opacity, colour, samples and stop.

#include "integrate/depth_march.h"
#include "support/march_ray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace zeta {
namespace depth_march_test {

/// What the product of per-step zeta and the exp of the summed depth may differ by: an ulp or
/// so per step over at most ~10^3 steps.
constexpr double kProductTolerance = 1e-12;

/// A smooth, non-negative density with structure along the ray.
double
wavyDensity(const openvdb::Vec3d& p)
{
    return 0.8 + 0.7 * std::sin(0.9 * p[0] + 0.3 * p[2]) * std::cos(0.4 * p[1]);
}

/// The telescoped ray and the product/sum (exact zeta) of the same medium, compared.
void
expectTelescopes(const RayLattice& ray, const std::vector<Span>& spans, double sigma, double background,
                 double minTransmittance, const std::string& what)
{
    EmissionAbsorption m;
    m.sigmaPerValue = sigma;
    m.Le = openvdb::Vec3d(0.5, 1.0, 2.0);
    m.backgroundValue = background;
    m.minTransmittance = minTransmittance;
    const RayResult product = marchRay<RiemannRule>(ray, ListSpans(spans), wavyDensity, ExactZeta{}, m);
    const double stop = minTransmittance > 0.0 ? -std::log(minTransmittance) / sigma
                                               : std::numeric_limits<double>::infinity();
    auto density = [](const openvdb::Vec3d& p) { return wavyDensity(p); };
    const DepthResult depth = integrateDepth(ray, ListSpans(spans), density, background, stop);
    const double T = std::exp(-sigma * depth.D), alpha = -std::expm1(-sigma * depth.D);
    EXPECT_NEAR(T, product.T, kProductTolerance * std::max(product.T, 1e-300)) << what;
    EXPECT_NEAR(alpha, product.alpha, kProductTolerance * product.alpha) << what;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.Le[c] * alpha, product.C[c], kProductTolerance * product.C[c]) << what;
    EXPECT_EQ(depth.samples, product.samples) << what;
    EXPECT_EQ(depth.spans, product.spans) << what;
    EXPECT_EQ(depth.terminated, product.terminated) << what;
}

RayLattice
makeRay(double length, double dt, double offset = 0.5)
{
    return RayLattice{openvdb::Vec3d(3.25, -1.5, 7.0), openvdb::Vec3d(0.6, 0.0, 0.8) * 1.25, length, dt, offset};
}

TEST(DepthMarch, WholeRaysTelescopeToTheProductSum)
{
    for (const double length : {0.2, 3.0, 10.3, 57.9}) {
        for (const double offset : {0.0, 0.5, 0.9}) {
            expectTelescopes(makeRay(length, 0.25, offset), {{0.0, length}}, 0.3, 0.0, 0.0,
                             "length " + std::to_string(length) + " offset " + std::to_string(offset));
        }
    }
}

TEST(DepthMarch, GapsHoldTheBackgroundAsTheProductsHomogeneousRuns)
{
    const RayLattice ray = makeRay(40.0, 0.5);
    const std::vector<Span> spans{{1.3, 6.2}, {9.0, 9.1}, {20.25, 33.0}};
    expectTelescopes(ray, spans, 0.4, 0.0, 0.0, "empty gaps");
    expectTelescopes(ray, spans, 0.4, 0.05, 0.0, "gaps of background 0.05");
    // A tail step that lies in a span, and one that does not.
    expectTelescopes(makeRay(39.8, 0.5), {{0.0, 39.8}}, 0.4, 0.0, 0.0, "tail in a span");
    expectTelescopes(makeRay(39.8, 0.5), {{0.0, 20.0}}, 0.4, 0.02, 0.0, "tail in a gap");
}

TEST(DepthMarch, StopsAtTheSampleThatTakesTBelowTheCutOff)
{
    // Thick enough that T passes 1e-6 inside a span, then inside a gap of background.
    expectTelescopes(makeRay(80.0, 0.5), {{0.0, 80.0}}, 2.0, 0.0, 1e-6, "stop in a span");
    expectTelescopes(makeRay(80.0, 0.5), {{0.0, 2.0}, {70.0, 80.0}}, 2.0, 0.9, 1e-6, "stop in a gap");
    expectTelescopes(makeRay(80.0, 0.5), {{0.0, 80.0}}, 2.0, 0.0, 1e-2, "a coarse cut-off");
}

TEST(DepthMarch, TinyDepthsKeepTheOpacitysRelativePrecision)
{
    // tau ~ 1e-12: 1 - T formed by subtraction would keep no digit of it.
    const RayLattice ray = makeRay(5.0, 0.25);
    auto density = [](const openvdb::Vec3d&) { return 1e-12; };
    const DepthResult depth = integrateDepth(ray, ListSpans({{0.0, 5.0}}), density, 0.0,
                                             std::numeric_limits<double>::infinity());
    const double x = 5e-12;  // 5 world units of density 1e-12
    EXPECT_NEAR(depth.D, x, 1e-12 * x);
    // The opacity the kernel forms, -expm1(-D), is x (1 - x/2) to 1e-12; 1 - exp(-D) errs by 1e-5.
    EXPECT_NEAR(-std::expm1(-depth.D), x * (1.0 - 0.5 * x), 1e-12 * x);
    EXPECT_GT(std::abs((1.0 - std::exp(-depth.D)) - x) / x, 1e-8) << "the test would not see a subtraction";
}

} // namespace depth_march_test
} // namespace zeta
