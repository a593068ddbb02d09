/// blackbody.h: the Planckian locus against published tables, the luminance against an
/// independent observer model, the limits T -> 0 and T -> inf, and the out-of-gamut clamp.

#include "scene/blackbody.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace zeta {
namespace blackbody_test {

using openvdb::Vec2d;
using openvdb::Vec3d;

/// Tables that give 5 digits: they were computed from the 1 nm observer table (we use the
/// 5 nm one) and an older c2; both move xy by a few 1e-5 at most.
constexpr double kFiveDigitTolerance = 1e-4;
/// Tables that give 4 digits: the rounding (5e-5) on top of the above.
constexpr double kFourDigitTolerance = 2e-4;

/// Y from the linear sRGB of an unclamped colour is exact up to a few roundings of numbers
/// of order 1 (the matrix product and its inverse).
constexpr double kLuminanceTolerance = 1e-12;

/// How close the luminance ratios come to those of the analytic observer (below): the fit
/// itself is good to about 1% of the peak of ȳ, which moves these ratios by at most 0.3%
/// between 2000 and 12000 K.
constexpr double kAnalyticObserverTolerance = 5e-3;

/// The IEC 61966-2-1 XYZ -> linear sRGB matrix, as published; its inverse gives back the
/// luminance Y of an unclamped colour.
const openvdb::Mat3d kXyzToRgb(3.2406, -1.5372, -0.4986,  //
                               -0.9689, 1.8758, 0.0415,   //
                               0.0557, -0.2040, 1.0570);

double
luminance(const Vec3d& rgb)
{
    return (kXyzToRgb.inverse() * rgb)[1];
}

/// CIE 1960 (u, v) -> CIE 1931 (x, y).
Vec2d
xyFromUv(double u, double v)
{
    const double d = 2.0 * u - 8.0 * v + 4.0;
    return Vec2d(3.0 * u / d, 2.0 * v / d);
}

void
expectChromaticity(double kelvin, const Vec2d& expected, double tolerance)
{
    const Vec2d xy = blackbodyChromaticity(kelvin);
    EXPECT_NEAR(xy[0], expected[0], tolerance) << kelvin << " K";
    EXPECT_NEAR(xy[1], expected[1], tolerance) << kelvin << " K";
}

TEST(Blackbody, IlluminantAChromaticity)
{
    // CIE 015:2004: illuminant A is a Planckian radiator at 2856 K (c2 = 1.4388e-2
    // m K; CODATA's 1.438777e-2 differs by 2e-6 relative), x = 0.44757, y = 0.40745.
    expectChromaticity(2856.0, Vec2d(0.44757, 0.40745), kFiveDigitTolerance);
}

TEST(Blackbody, PlanckianLocusMatchesRobertsonTable)
{
    // Robertson, J. Opt. Soc. Am. 58, 1528 (1968), reprinted in Wyszecki & Stiles, "Color
    // Science" (2nd ed., 1982): the Planckian locus in CIE 1960 (u, v) at reciprocal
    // temperatures in mired (1e6 / K).
    struct Row {
        double mired, u, v;
    };
    const Row rows[] = {{100, 0.19032, 0.29326}, {200, 0.21142, 0.32312}, {300, 0.24010, 0.34308},
                        {400, 0.27218, 0.35407}, {500, 0.30505, 0.35907}, {600, 0.33724, 0.36051}};
    for (const Row& r : rows) expectChromaticity(1e6 / r.mired, xyFromUv(r.u, r.v), kFiveDigitTolerance);
}

TEST(Blackbody, PlanckianLocusMatchesFourDigitTable)
{
    // xy of the Planckian radiator, CIE 1931 2° observer, 4 digits, as tabulated in Judd &
    // Wyszecki, "Color in Business, Science and Industry" (3rd ed., 1975), p. 164.
    struct Row {
        double kelvin, x, y;
    };
    const Row rows[] = {{1000, 0.6528, 0.3444}, {1600, 0.5732, 0.3993}, {2000, 0.5267, 0.4133},
                        {3000, 0.4369, 0.4041}, {3600, 0.3999, 0.3879}};
    for (const Row& r : rows) expectChromaticity(r.kelvin, Vec2d(r.x, r.y), kFourDigitTolerance);
    // Two more points of the same 4-digit locus, as commonly tabulated.
    expectChromaticity(6500.0, Vec2d(0.3135, 0.3237), kFourDigitTolerance);
    expectChromaticity(10000.0, Vec2d(0.2807, 0.2884), kFourDigitTolerance);
}

TEST(Blackbody, HotLimitIsRayleighJeans)
{
    // Robertson's row at 0 mired: the locus point of infinite temperature.
    const Vec2d infinite = xyFromUv(0.18006, 0.26352);
    expectChromaticity(1e7, infinite, kFiveDigitTolerance);
    expectChromaticity(std::numeric_limits<double>::infinity(), infinite, kFiveDigitTolerance);
    // B -> 2 c k T / λ^4 (1 - u/2), u = hc / λkT <= 0.004 in the visible at 1e7 K: doubling T
    // doubles Y to within 1 + u/4.
    const double ratio = luminance(blackbodyRgb(2e7)) / luminance(blackbodyRgb(1e7));
    EXPECT_GT(ratio, 2.0);
    EXPECT_LT(ratio, 2.0 * (1.0 + 0.004 / 4.0));
}

TEST(Blackbody, ColdLimitIsTheRedEndOfTheSpectralLocus)
{
    // Wien's regime: the longest wavelength wins, and beyond 700 nm the CIE 1931 spectral
    // locus sits at x = 0.7347, y = 0.2653 (CIE 015:2004).
    const Vec2d redEnd(0.7347, 0.2653);
    expectChromaticity(100.0, redEnd, kFourDigitTolerance);
    expectChromaticity(1.0, redEnd, kFourDigitTolerance);
    expectChromaticity(std::numeric_limits<double>::denorm_min(), redEnd, kFourDigitTolerance);
}

TEST(Blackbody, LuminanceIsOneAt6500K)
{
    EXPECT_NEAR(luminance(blackbodyRgb(6500.0)), 1.0, kLuminanceTolerance);
}

/// ȳ(λ) of Wyman, Sloan & Shirley, "Simple Analytic Approximations to the CIE XYZ Color
/// Matching Functions", JCGT 2(2), 2013, the multi-lobe fit: two piecewise Gaussians, no
/// table. Integrated below by Simpson's rule on 1 nm, it is a luminance independent of
/// blackbody.cpp's data and quadrature.
double
analyticYBar(double nm)
{
    const auto lobe = [nm](double mu, double sigmaBelow, double sigmaAbove) {
        const double t = (nm - mu) / (nm < mu ? sigmaBelow : sigmaAbove);
        return std::exp(-0.5 * t * t);
    };
    return 0.821 * lobe(568.8, 46.9, 40.5) + 0.286 * lobe(530.9, 16.3, 31.1);
}

/// Planck's law up to a constant factor, λ in nm.
double
planck(double nm, double kelvin)
{
    const double c2 = 6.62607015e-34 * 299792458.0 / 1.380649e-23;  // h c / k_B, m K
    return std::pow(nm, -5.0) / std::expm1(c2 / (nm * 1e-9 * kelvin));
}

/// ∫ ȳ B dλ over 360–830 nm with the analytic ȳ, Simpson's rule on 1 nm steps.
double
analyticLuminance(double kelvin)
{
    constexpr int kFirstNm = 360, kLastNm = 830;
    double sum = 0.0;
    for (int nm = kFirstNm; nm <= kLastNm; ++nm) {
        const double w = (nm == kFirstNm || nm == kLastNm) ? 1.0 : ((nm - kFirstNm) % 2 ? 4.0 : 2.0);
        sum += w * analyticYBar(nm) * planck(nm, kelvin);
    }
    return sum / 3.0;
}

TEST(Blackbody, LuminanceRatiosMatchAnIndependentObserverModel)
{
    for (const double kelvin : {2000.0, 3000.0, 4000.0, 6000.0, 12000.0}) {
        const double expected = analyticLuminance(kelvin) / analyticLuminance(6500.0);
        const double got = luminance(blackbodyRgb(kelvin));
        EXPECT_NEAR(got / expected, 1.0, kAnalyticObserverTolerance) << kelvin << " K";
    }
    // Y(3000 K) / Y(6000 K) itself, about 0.0138.
    const double expected = analyticLuminance(3000.0) / analyticLuminance(6000.0);
    const double got = luminance(blackbodyRgb(3000.0)) / luminance(blackbodyRgb(6000.0));
    EXPECT_NEAR(got / expected, 1.0, kAnalyticObserverTolerance);
}

TEST(Blackbody, LuminanceGrowsWithTemperature)
{
    // From where blackbodyRgb stops underflowing to far beyond any flame, 1% steps.
    constexpr double kStepFactor = 1.01;
    double previous = 0.0;
    for (double kelvin = 30.0; kelvin < 1e7; kelvin *= kStepFactor) {
        const Vec3d rgb = blackbodyRgb(kelvin);
        // The red channel: it is never clamped, so it holds even where Y of the clamped
        // colour would not be the blackbody's.
        ASSERT_GT(rgb[0], previous) << kelvin << " K";
        previous = rgb[0];
    }
    // Y itself, where nothing is clamped.
    double previousY = 0.0;
    for (double kelvin = 2000.0; kelvin < 1e7; kelvin *= kStepFactor) {
        const double y = luminance(blackbodyRgb(kelvin));
        ASSERT_GT(y, previousY) << kelvin << " K";
        previousY = y;
    }
}

TEST(Blackbody, ColorHasUnitLuminance)
{
    // Temperatures whose colour is inside the sRGB gamut (nothing clamped).
    for (const double kelvin : {2000.0, 2856.0, 4000.0, 6500.0, 12000.0, 1e5, 1e7}) {
        EXPECT_NEAR(luminance(blackbodyColor(kelvin)), 1.0, kLuminanceTolerance) << kelvin << " K";
    }
}

TEST(Blackbody, RgbIsColorTimesRelativeLuminance)
{
    // One scale factor, the same for all three channels.
    constexpr double kTolerance = 1e-13;
    for (const double kelvin : {1000.0, 2000.0, 6500.0, 12000.0}) {
        const Vec3d rgb = blackbodyRgb(kelvin), color = blackbodyColor(kelvin);
        const double scale = rgb[0] / color[0];
        for (int c = 1; c < 3; ++c) {
            if (color[c] == 0.0) {
                EXPECT_EQ(rgb[c], 0.0);
            } else {
                EXPECT_NEAR(rgb[c] / color[c] / scale, 1.0, kTolerance) << kelvin << " K";
            }
        }
    }
}

TEST(Blackbody, WhiteNear6500K)
{
    // The 6500 K Planckian radiator is not D65 (the sRGB white): D65 sits just above the
    // locus, so the blackbody is a little magenta, r and b about 4% above g.
    constexpr double kWhiteTolerance = 0.05;
    const Vec3d c = blackbodyColor(6500.0);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[i], 1.0, kWhiteTolerance) << i;
    EXPECT_GT(c[0], c[1]);
    EXPECT_GT(c[2], c[1]);
}

TEST(Blackbody, ReddishWhenCoolBluishWhenHot)
{
    const Vec3d warm = blackbodyColor(2000.0);
    EXPECT_GT(warm[0], warm[1]);
    EXPECT_GT(warm[1], warm[2]);
    const Vec3d hot = blackbodyColor(12000.0);
    EXPECT_GT(hot[2], hot[0]);
    EXPECT_GT(hot[2], hot[1]);
}

TEST(Blackbody, OutOfGamutComponentsAreClamped)
{
    // At 1000 K linear blue is about -0.09, at 800 K green is negative too.
    EXPECT_EQ(blackbodyColor(1000.0)[2], 0.0);
    EXPECT_GT(blackbodyColor(1000.0)[1], 0.0);
    EXPECT_EQ(blackbodyColor(800.0)[1], 0.0);
    // So the clamped colour is brighter than the blackbody, by at most the 830 nm limit.
    EXPECT_GT(luminance(blackbodyColor(1000.0)), 1.0);
    EXPECT_LT(luminance(blackbodyColor(1.0)), 1.6);
}

TEST(Blackbody, FiniteAndNonNegativeEverywhere)
{
    for (const double kelvin : {1.0, 100.0, 500.0, 1e5, 1e7, 1e300}) {
        const Vec3d rgb = blackbodyRgb(kelvin), color = blackbodyColor(kelvin);
        const Vec2d xy = blackbodyChromaticity(kelvin);
        for (int i = 0; i < 3; ++i) {
            EXPECT_TRUE(std::isfinite(rgb[i]) && rgb[i] >= 0.0) << kelvin << " K: rgb " << rgb;
            EXPECT_TRUE(std::isfinite(color[i]) && color[i] >= 0.0) << kelvin << " K: color " << color;
        }
        EXPECT_TRUE(std::isfinite(xy[0]) && std::isfinite(xy[1])) << kelvin << " K: xy " << xy;
    }
    // Luminance relative to 6500 K underflows below about 24 K: black, not NaN.
    EXPECT_EQ(blackbodyRgb(1.0), Vec3d(0.0));
}

TEST(Blackbody, NonPositiveAndNaNTemperaturesGiveZero)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const double kelvin : {0.0, -0.0, -300.0, -std::numeric_limits<double>::infinity(), nan}) {
        EXPECT_EQ(blackbodyRgb(kelvin), Vec3d(0.0)) << kelvin;
        EXPECT_EQ(blackbodyColor(kelvin), Vec3d(0.0)) << kelvin;
        EXPECT_EQ(blackbodyChromaticity(kelvin), Vec2d(0.0)) << kelvin;
    }
}

TEST(Blackbody, InfiniteTemperature)
{
    const double inf = std::numeric_limits<double>::infinity();
    const Vec3d rgb = blackbodyRgb(inf), color = blackbodyColor(inf);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(rgb[i], inf) << i;
        EXPECT_TRUE(std::isfinite(color[i])) << i;
    }
    EXPECT_NEAR(luminance(color), 1.0, kLuminanceTolerance);
}

} // namespace blackbody_test
} // namespace zeta
