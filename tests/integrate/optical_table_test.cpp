/// OpticalTable: 1 - zeta(x) from the tabulated phi, against -expm1(-x).

#include "integrate/optical_table.h"
#include "integrate/quadrature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>

namespace zeta {
namespace optical_table_test {

/// @brief Linear interpolation of phi on nodes h apart errs by at most h^2/8 * max|phi''|.
/// @details phi(x) = integral over s in [0,1] of exp(-x s), so phi''(x) = integral of
/// s^2 exp(-x s), which is positive, decreasing for x >= 0 and 1/3 at x = 0. Hence
/// |phi_table - phi| <= h^2/8 * 1/3 = h^2/24, the constant the header promises.
constexpr double kPhiInterpolationFactor = 1.0 / 24.0;

/// Guards the last bits of the comparison itself: the tabulated phi values, u = x / h and
/// the final product each round once or twice; a handful of ulps covers them all.
constexpr double kRoundingSlack = 16.0 * DBL_EPSILON;

/// The fraction of the bound a coarse, shallow table's worst error must reach: the bound
/// is tight there (phi'' stays near its maximum 1/3), so much less would mean it is not
/// the interpolation error it claims to bound.
constexpr double kBoundTightness = 0.25;

/// Relative precision 1 - zeta must keep for tiny steps. A "1 - rounded zeta" loses it:
/// 1 - exp(-1e-12) in double is already 2e-5 off relative.
constexpr double kTinyDepthRelativeTolerance = 1e-9;

double
exactOneMinusZeta(double x)
{
    return -std::expm1(-x);
}

/// The relative error bound of oneMinusZeta(x) for a table of node spacing h.
/// @details oneMinusZeta = x * phi_table(x) with x exact, so its relative error is that of
/// phi_table, i.e. the absolute phi error (<= h^2/24) divided by phi(x).
double
relativeBound(double h, double x)
{
    return kPhiInterpolationFactor * h * h / OpticalTable::phi(x) + kRoundingSlack;
}

double
relativeError(double value, double exact)
{
    return std::abs(value - exact) / exact;
}

TEST(OpticalTable, PhiAtZeroIsOne)
{
    EXPECT_EQ(OpticalTable::phi(0.0), 1.0);
    // Continuous there: the smallest positive depths give 1 too, not 0/0.
    EXPECT_EQ(OpticalTable::phi(std::numeric_limits<double>::denorm_min()), 1.0);
}

TEST(OpticalTable, RelativeErrorWithinInterpolationBoundForSeveralSizes)
{
    /// Evaluation points per table interval: nodes, midpoints (where the error peaks) and
    /// points in between. Tables past kSampledIntervals get as many points, spread out.
    constexpr int kPointsPerInterval = 8;
    constexpr int kSampledIntervals = 512;
    for (const double maxDepth : {0.25, 1.0, 5.0, 40.0}) {
        for (const int size : {1, 3, 16, 257, 4096}) {
            const OpticalTable table(maxDepth, size);
            ASSERT_EQ(table.size(), size);
            ASSERT_EQ(table.maxDepth(), maxDepth);
            const double h = maxDepth / size;
            const int points = std::min(size, kSampledIntervals) * kPointsPerInterval;
            double worst = 0.0;
            for (int k = 1; k <= points; ++k) {
                const double x = maxDepth * k / points;
                const double value = table.oneMinusZeta(x), exact = exactOneMinusZeta(x);
                const double e = relativeError(value, exact);
                worst = std::max(worst, e / relativeBound(h, x));
                ASSERT_LE(e, relativeBound(h, x)) << "maxDepth " << maxDepth << " size " << size << " x " << x;
            }
            if (size <= 3 && maxDepth <= 1.0) {
                EXPECT_GT(worst, kBoundTightness) << "maxDepth " << maxDepth << " size " << size;
            }
        }
    }
}

TEST(OpticalTable, KeepsRelativePrecisionForTinyDepths)
{
    // The premise: forming 1 - zeta from a rounded zeta fails this tolerance.
    ASSERT_GT(relativeError(1.0 - std::exp(-1e-12), exactOneMinusZeta(1e-12)), kTinyDepthRelativeTolerance);

    const OpticalTable table(1.0, 4096);
    for (const double x : {1e-12, 1e-9, 1e-6}) {
        EXPECT_LT(relativeError(table.oneMinusZeta(x), exactOneMinusZeta(x)), kTinyDepthRelativeTolerance)
            << "x " << x;
    }
    EXPECT_EQ(table.oneMinusZeta(0.0), 0.0);
}

TEST(OpticalTable, ExactBranchBeyondMaxTabulatedDepth)
{
    const OpticalTable table(1e6, 64);
    EXPECT_EQ(table.maxDepth(), OpticalTable::kMaxTabulatedDepth) << "the table is clamped";
    for (const double x : {50.0, 1e3, 1e6, std::numeric_limits<double>::infinity()}) {
        const double value = table.oneMinusZeta(x);
        EXPECT_FALSE(std::isnan(value)) << "x " << x;
        EXPECT_EQ(value, 1.0) << "x " << x;
    }
    // At and just past the clamp the exact branch answers, bit for bit.
    for (const double x : {OpticalTable::kMaxTabulatedDepth, 40.5}) {
        EXPECT_EQ(table.oneMinusZeta(x), exactOneMinusZeta(x)) << "x " << x;
    }
}

TEST(OpticalTable, JustBelowMaxDepthStaysInTheLastInterval)
{
    // (maxDepth, size) pairs where nextafter(maxDepth, 0) / h rounds up to size: an
    // unguarded index would read the node past the end.
    struct Case {
        double maxDepth;
        int size;
        bool roundsUp;  ///< whether nextafter(maxDepth, 0) * size / maxDepth rounds to size
    };
    for (const Case c : {Case{0.1, 10, true}, Case{7.3, 3, true}, Case{1.0, 4096, false}, Case{40.0, 1, false}}) {
        const OpticalTable table(c.maxDepth, c.size);
        const double x = std::nextafter(c.maxDepth, 0.0);
        ASSERT_EQ(int(x * (c.size / c.maxDepth)) == c.size, c.roundsUp) << "premise about the rounding";
        const double value = table.oneMinusZeta(x);
        EXPECT_TRUE(std::isfinite(value));
        EXPECT_LE(relativeError(value, exactOneMinusZeta(x)), relativeBound(c.maxDepth / c.size, x))
            << "maxDepth " << c.maxDepth << " size " << c.size;
    }
}

TEST(OpticalTable, SizeOneTableInterpolatesBetweenItsTwoNodes)
{
    const OpticalTable table(2.0, 1);
    EXPECT_EQ(table.size(), 1);
    EXPECT_EQ(table.oneMinusZeta(0.0), 0.0);
    // At x = maxDepth it leaves the table for the exact branch; below, the one chord.
    EXPECT_EQ(table.oneMinusZeta(2.0), exactOneMinusZeta(2.0));
    const double chord = 1.0 + (OpticalTable::phi(2.0) - 1.0) * 0.5;
    EXPECT_NEAR(table.oneMinusZeta(1.0), chord, kRoundingSlack);
    EXPECT_LE(relativeError(table.oneMinusZeta(1.0), exactOneMinusZeta(1.0)), relativeBound(2.0, 1.0));
}

TEST(OpticalTable, ZeroMaxDepthAnswersEverythingExactly)
{
    for (const double maxDepth : {0.0, -3.0}) {
        const OpticalTable table(maxDepth, 16);
        EXPECT_EQ(table.maxDepth(), 0.0);
        for (const double x : {0.0, 1e-12, 0.5, 3.0, 100.0}) {
            const double value = table.oneMinusZeta(x);
            EXPECT_EQ(value, exactOneMinusZeta(x)) << "maxDepth " << maxDepth << " x " << x;
        }
    }
}

/// The combined step of ExactZeta and TableZeta: both 1 - zeta and zeta keep their relative
/// precision from depth 1e-12 (1 - zeta tiny) to 700 (zeta tiny), across zeta = 1/2 where
/// the formula switches, with one transcendental per call.
TEST(ZetaStep, BothHalvesKeepTheirRelativePrecisionAtEveryDepth)
{
    // Nodes 2/4096 apart: phi errs by h^2/24 = 1e-8 relative on thin steps; past ln 2 and
    // past the table's end the exact formulas answer.
    const OpticalTable table(2.0, 4096);
    const TableZeta tabulated{&table};
    constexpr double kExactRelative = 4e-16;  // a couple of double roundings
    constexpr double kTableRelative = 1e-7;   // the table's interpolation, with margin
    for (double x = 1e-12; x < 700.0; x *= 1.37) {
        for (const double xs : {x, std::numbers::ln2 * (1.0 - 1e-15), std::numbers::ln2}) {
            const long double omzRef = -std::expm1(-(long double)xs), zRef = std::exp(-(long double)xs);
            double omz, z;
            ExactZeta{}.step(xs, omz, z);
            EXPECT_NEAR(omz / double(omzRef), 1.0, kExactRelative) << "x " << xs;
            EXPECT_NEAR(z / double(zRef), 1.0, kExactRelative) << "x " << xs;
            tabulated.step(xs, omz, z);
            EXPECT_NEAR(omz / double(omzRef), 1.0, kTableRelative) << "table x " << xs;
            EXPECT_NEAR(z / double(zRef), 1.0, kTableRelative) << "table x " << xs;
            EXPECT_GE(z, 0.0);
        }
    }
}

} // namespace optical_table_test
} // namespace zeta
