/// marchRay on hand-built lattices: closed forms, the homogeneous-run shortcut, early
/// termination, tiny optical depths, the tail step, and which samples span sources take.

#include "integrate/ray_march.h"
#include "support/march_ray.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace zeta {
namespace ray_march_test {

/// What stepwise and closed-form sums may differ by: each of at most ~10^4 steps rounds
/// by about an ulp, so 1e-12 relative leaves room while catching any missed or extra step.
constexpr double kClosedFormTolerance = 1e-12;

/// The relative precision alpha must keep for a total optical depth of 1e-9.
constexpr double kTinyAlphaTolerance = 1e-6;

/// The largest per-step optical depth the test table covers (beyond: its exact branch).
constexpr double kTableDepth = 4.0;
constexpr int kTableSize = 4096;

const OpticalTable&
testTable()
{
    static const OpticalTable table(kTableDepth, kTableSize);
    return table;
}

/// Calls f(rule, zeta, name) for both rules and both ways of forming 1 - zeta.
template <typename F>
void
forEachRuleAndZeta(F&& f)
{
    const TableZeta table{&testTable()};
    f(RiemannRule{}, ExactZeta{}, "riemann/exact");
    f(RiemannRule{}, table, "riemann/table");
    f(MaxRule{}, ExactZeta{}, "max/exact");
    f(MaxRule{}, table, "max/table");
}

/// A ray that is not axis-aligned and whose index space is not world space.
RayLattice
makeRay(double length, double dt)
{
    return RayLattice{openvdb::Vec3d(3.25, -1.5, 7.0), openvdb::Vec3d(0.6, 0.0, 0.8) * 1.25, length, dt};
}

/// The ray time of index position @a p on @a ray (through the z component).
double
timeOf(const RayLattice& ray, const openvdb::Vec3d& p)
{
    return (p[2] - ray.entry[2]) / ray.dir[2];
}

EmissionAbsorption
medium(double sigma, double backgroundValue = 0.0, double minTransmittance = 0.0)
{
    EmissionAbsorption m;
    m.sigmaPerValue = sigma;
    m.Le = openvdb::Vec3d(0.5, 1.0, 2.0);
    m.backgroundValue = backgroundValue;
    m.minTransmittance = minTransmittance;
    return m;
}

bool
relativelyClose(double a, double b, double tol)
{
    return std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b));
}

void
expectSameResult(const RayResult& a, const RayResult& b, double tol, const std::string& what)
{
    EXPECT_PRED3(relativelyClose, a.T, b.T, tol) << what;
    EXPECT_PRED3(relativelyClose, a.alpha, b.alpha, tol) << what;
    for (int c = 0; c < 3; ++c) EXPECT_PRED3(relativelyClose, a.C[c], b.C[c], tol) << what << " channel " << c;
    EXPECT_EQ(a.terminated, b.terminated) << what;
}

/// Bit-for-bit equality of what two rays accumulated.
void
expectIdenticalResult(const RayResult& a, const RayResult& b, const std::string& what)
{
    EXPECT_EQ(a.T, b.T) << what;
    EXPECT_EQ(a.alpha, b.alpha) << what;
    EXPECT_EQ(a.C, b.C) << what;
    EXPECT_EQ(a.terminated, b.terminated) << what;
}

TEST(RayMarch, HomogeneousRayMatchesClosedForm)
{
    const double sigma = 0.7, value = 1.3;
    for (const double length : {10.3, 3.0, 0.2}) {
        const RayLattice ray = makeRay(length, 0.25);
        const EmissionAbsorption m = medium(sigma);
        const RayResult r = marchRay<RiemannRule>(ray, WholeRay(length), [&](const openvdb::Vec3d&) { return value; },
                                                  ExactZeta{}, m);
        const double T = std::exp(-sigma * value * length);
        EXPECT_PRED3(relativelyClose, r.T, T, kClosedFormTolerance) << "length " << length;
        EXPECT_PRED3(relativelyClose, r.alpha, 1.0 - T, kClosedFormTolerance) << "length " << length;
        for (int c = 0; c < 3; ++c) {
            EXPECT_PRED3(relativelyClose, r.C[c], m.Le[c] * (1.0 - T), kClosedFormTolerance) << "length " << length;
        }
        const bool hasTail = ray.length - double(ray.fullSteps()) * ray.dt > 0.0;
        EXPECT_EQ(r.samples, std::uint64_t(ray.fullSteps()) + (hasTail ? 1 : 0)) << "length " << length;
        EXPECT_FALSE(r.terminated);
    }
}

/// n addStep calls, stopping as the march loop stops; returns whether it terminated.
template <typename RuleT, typename ZetaT>
bool
addStepwise(RayResult& r, std::int64_t n, double x, const ZetaT& zeta, const EmissionAbsorption& m)
{
    for (std::int64_t i = 0; i < n; ++i) {
        const double omz = zeta.oneMinusZeta(x);
        r.addStep<RuleT>(x, omz, zeta.zeta(x, omz), m.Le);
        if (r.T < m.minTransmittance) return true;
    }
    return false;
}

/// A ray already part way through: the run must scale by the T it starts from.
RayResult
partWayThrough(double T)
{
    RayResult r;
    r.T = T;
    r.alpha = 1.0 - T;
    r.C = openvdb::Vec3d(0.1, 0.2, 0.3);
    return r;
}

TEST(RayMarch, HomogeneousRunEqualsIndividualSteps)
{
    forEachRuleAndZeta([](auto rule, const auto& zeta, const char* name) {
        using RuleT = decltype(rule);
        int terminations = 0, runs = 0;
        for (const double x : {1e-3, 0.3, 2.5}) {
            for (const std::int64_t n : {1, 7, 100}) {
                for (const double T0 : {1.0, 0.37}) {
                    // 0 never stops; the others stop mid-run for some (x, n), never within
                    // rounding of a step boundary.
                    for (const double minT : {0.0, 1e-6, 0.05}) {
                        const EmissionAbsorption m = medium(1.0, 0.0, minT);
                        RayResult stepwise = partWayThrough(T0), run = partWayThrough(T0);
                        const bool stepwiseStopped = addStepwise<RuleT>(stepwise, n, x, zeta, m);
                        const bool runStopped = detail::addHomogeneousRun<RuleT>(run, n, x, zeta, m);
                        run.terminated = runStopped;
                        stepwise.terminated = stepwiseStopped;
                        const std::string what = std::string(name) + " x " + std::to_string(x) + " n " +
                                                 std::to_string(n) + " T0 " + std::to_string(T0) + " minT " +
                                                 std::to_string(minT);
                        expectSameResult(run, stepwise, kClosedFormTolerance, what);
                        terminations += runStopped ? 1 : 0;
                        ++runs;
                    }
                }
            }
        }
        // Both branches of the shortcut were exercised.
        EXPECT_GT(terminations, 0) << name;
        EXPECT_LT(terminations, runs) << name;
    });
}

TEST(RayMarch, HomogeneousRunOfOpaqueStepsLeavesNoTransmittance)
{
    // 1 - zeta rounds to 1: the run treats the step as opaque (T = 0). Stepwise, exact zeta
    // keeps exp(-x) > 0, a transmittance below any visible contribution.
    const double x = 45.0;
    forEachRuleAndZeta([x](auto rule, const auto& zeta, const char* name) {
        using RuleT = decltype(rule);
        for (const double minT : {0.0, 1e-6}) {
            const EmissionAbsorption m = medium(1.0, 0.0, minT);
            RayResult stepwise = partWayThrough(0.37), run = partWayThrough(0.37);
            const bool stepwiseStopped = addStepwise<RuleT>(stepwise, 5, x, zeta, m);
            const bool runStopped = detail::addHomogeneousRun<RuleT>(run, 5, x, zeta, m);
            const std::string what = std::string(name) + " minT " + std::to_string(minT);
            EXPECT_EQ(runStopped, stepwiseStopped) << what;
            EXPECT_EQ(runStopped, minT > 0.0) << what;
            EXPECT_EQ(run.T, 0.0) << what;
            EXPECT_LE(stepwise.T, 0.37 * DBL_EPSILON) << what;
            EXPECT_PRED3(relativelyClose, run.alpha, stepwise.alpha, kClosedFormTolerance) << what;
            for (int c = 0; c < 3; ++c) {
                EXPECT_PRED3(relativelyClose, run.C[c], stepwise.C[c], kClosedFormTolerance) << what;
            }
        }
    });
}

TEST(RayMarch, EmptyHomogeneousRunsChangeNothing)
{
    const EmissionAbsorption m = medium(1.0, 0.0, 1e-6);
    const RayResult before = partWayThrough(0.37);
    const std::vector<std::pair<std::int64_t, double>> empties = {{0, 0.3}, {-2, 0.3}, {5, 0.0}};
    for (const auto& [n, x] : empties) {
        RayResult r = before;
        EXPECT_FALSE(detail::addHomogeneousRun<MaxRule>(r, n, x, ExactZeta{}, m));
        expectIdenticalResult(r, before, "n " + std::to_string(n) + " x " + std::to_string(x));
    }
}

TEST(RayMarch, EarlyTerminationStopsRightAfterTheFirstStepBelowMinTransmittance)
{
    const double dt = 0.5, sigma = 0.6, minT = 1e-3;  // 0.3 per step: stops after step 24
    const RayLattice ray = makeRay(100.0, dt);
    const double zeta = std::exp(-sigma * dt);
    // The step after which T first drops below minT, with the loop's own arithmetic.
    std::uint64_t expectedSteps = 0;
    double T = 1.0;
    while (!(T < minT)) {
        T *= zeta;
        ++expectedSteps;
    }
    ASSERT_LT(expectedSteps, std::uint64_t(ray.fullSteps()));

    std::uint64_t calls = 0;
    const RayResult r = marchRay<RiemannRule>(ray, WholeRay(ray.length), [&](const openvdb::Vec3d&) {
        ++calls;
        return 1.0;
    }, ExactZeta{}, medium(sigma, 0.0, minT));
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(calls, expectedSteps);
    EXPECT_EQ(r.samples, expectedSteps);
    EXPECT_EQ(r.T, T);
}

TEST(RayMarch, EarlyTerminationInTheTailStep)
{
    // Two full steps leave T = e^-2; the half-length tail takes it to e^-2.5 < e^-2.2.
    const RayLattice ray = makeRay(2.5, 1.0);
    const RayResult r = marchRay<RiemannRule>(ray, WholeRay(ray.length), [](const openvdb::Vec3d&) { return 1.0; },
                                              ExactZeta{}, medium(1.0, 0.0, std::exp(-2.2)));
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.samples, 3u);
    EXPECT_PRED3(relativelyClose, r.T, std::exp(-2.5), kClosedFormTolerance);
}

TEST(RayMarch, ZeroMinTransmittanceNeverStops)
{
    // 50 per step: T underflows to exactly 0, which is not below 0.
    const RayLattice ray = makeRay(20.2, 0.5);
    forEachRuleAndZeta([&](auto rule, const auto& zeta, const char* name) {
        std::uint64_t calls = 0;
        const RayResult r = marchRay<decltype(rule)>(ray, WholeRay(ray.length), [&](const openvdb::Vec3d&) {
            ++calls;
            return 100.0;
        }, zeta, medium(1.0, 0.0, 0.0));
        EXPECT_FALSE(r.terminated) << name;
        EXPECT_EQ(r.T, 0.0) << name;
        EXPECT_EQ(calls, std::uint64_t(ray.fullSteps()) + 1) << name << ": every sample, tail included";
    });
}

TEST(RayMarch, AlphaKeepsRelativePrecisionForTinyOpticalDepth)
{
    // 10^4 steps of 1e-13 each: total optical depth 1e-9.
    const double dt = 0.125, length = 1250.0, totalDepth = 1e-9;
    const RayLattice ray = makeRay(length, dt);
    ASSERT_EQ(ray.fullSteps(), 10000);
    const EmissionAbsorption m = medium(totalDepth / length);
    const double expected = -std::expm1(-totalDepth);
    forEachRuleAndZeta([&](auto rule, const auto& zeta, const char* name) {
        const RayResult r = marchRay<decltype(rule)>(ray, WholeRay(ray.length),
                                                     [](const openvdb::Vec3d&) { return 1.0; }, zeta, m);
        EXPECT_LT(std::abs(r.alpha - expected) / expected, kTinyAlphaTolerance) << name;
        // The premise: alpha is worth accumulating, 1 - T from the product of rounded
        // zetas misses this tolerance.
        EXPECT_GT(std::abs((1.0 - r.T) - expected) / expected, kTinyAlphaTolerance) << name;
    });
}

TEST(RayMarch, TailStepMatchesClosedForm)
{
    const double sigma = 0.9, value = 0.8, dt = 0.25;
    for (const double length : {10.3, 0.2, 3.0}) {
        const RayLattice ray = makeRay(length, dt);
        const std::int64_t K = ray.fullSteps();
        const double tail = length - double(K) * dt;
        const double x = sigma * dt * value, xTail = sigma * tail * value;
        forEachRuleAndZeta([&](auto rule, const auto& zetaMode, const char* name) {
            using RuleT = decltype(rule);
            // The full steps use the mode's 1 - zeta (the table's is not exp's to 1e-12);
            // the tail always an exact one for its real length.
            const double omz = zetaMode.oneMinusZeta(x), zeta = zetaMode.zeta(x, omz);
            const double zetaK = std::pow(zeta, double(K)), T = zetaK * std::exp(-xTail);
            const RayResult r = marchRay<RuleT>(ray, WholeRay(length), [&](const openvdb::Vec3d&) { return value; },
                                                zetaMode, medium(sigma));
            // Both rules sum a geometric series over the full steps, then add the tail:
            // Riemann weights step i by 1 - zeta_i, Max by x_i.
            const double tailAlpha = zetaK * -std::expm1(-xTail);
            const double alpha = omz * (1.0 - zetaK) / (1.0 - zeta) + tailAlpha;
            const double weight = std::is_same_v<RuleT, RiemannRule>
                                      ? alpha
                                      : x * (1.0 - zetaK) / (1.0 - zeta) + zetaK * xTail;
            const std::string what = std::string(name) + " length " + std::to_string(length);
            EXPECT_PRED3(relativelyClose, r.T, T, kClosedFormTolerance) << what;
            EXPECT_PRED3(relativelyClose, r.alpha, alpha, kClosedFormTolerance) << what;
            EXPECT_PRED3(relativelyClose, r.C[1], weight, kClosedFormTolerance) << what;
            EXPECT_EQ(r.samples, std::uint64_t(K) + (tail > 0.0 ? 1 : 0)) << what;
        });
    }
}

/// Density on the ray: zero except bumps strictly inside the spans used below (so no
/// lattice sample near a span end is non-zero).
double
bumps(double t)
{
    auto bump = [t](double a, double b) { return t > a && t < b ? 1.5 * std::sin(M_PI * (t - a) / (b - a)) : 0.0; };
    return bump(0.1, 0.35) + bump(1.2, 2.8) + bump(5.2, 7.3) + bump(9.5, 10.28);
}

TEST(RayMarch, PartialSpansWithZeroBackgroundMatchWholeRay)
{
    const RayLattice ray = makeRay(10.3, 0.25);
    auto density = [&](const openvdb::Vec3d& p) { return bumps(timeOf(ray, p)); };
    // The first starts before the ray, the last runs past its end and covers the tail; the
    // second list leaves the tail (and the last bump) out.
    const std::vector<std::vector<Span>> lists = {
        {{-1.0, 0.4}, {1.0, 3.0}, {5.0, 7.5}, {9.4, 50.0}},
        {{-1.0, 0.4}, {1.0, 3.0}, {5.0, 7.5}},
    };
    for (std::size_t l = 0; l < lists.size(); ++l) {
        auto zeroPastSpans = [&](const openvdb::Vec3d& p) {
            const double t = timeOf(ray, p);
            return l == 1 && t > 7.5 ? 0.0 : density(p);
        };
        forEachRuleAndZeta([&](auto rule, const auto& zeta, const char* name) {
            using RuleT = decltype(rule);
            const std::string what = std::string(name) + " list " + std::to_string(l);
            const RayResult whole = marchRay<RuleT>(ray, WholeRay(ray.length), zeroPastSpans, zeta, medium(1.2));
            const RayResult sparse = marchRay<RuleT>(ray, ListSpans(lists[l]), zeroPastSpans, zeta, medium(1.2));
            // A zero-density step multiplies T by exactly 1 and adds exactly 0: skipping
            // those samples changes no bit.
            expectIdenticalResult(sparse, whole, what);
            EXPECT_LT(sparse.samples, whole.samples) << what;
            EXPECT_EQ(sparse.spans, lists[l].size()) << what;
            EXPECT_GT(whole.alpha, 0.5) << what << ": the bumps must show";
        });
    }
    // Span lengths are clipped to the ray.
    const RayResult r =
        marchRay<RiemannRule>(ray, ListSpans(lists[0]), density, ExactZeta{}, medium(1.2));
    EXPECT_NEAR(r.spanLength, 0.4 + 2.0 + 2.5 + (10.3 - 9.4), kClosedFormTolerance * 10.3);
}

TEST(RayMarch, NonZeroBackgroundGapsAreIntegratedInClosedForm)
{
    const RayLattice ray = makeRay(10.3, 0.25);
    const std::vector<Span> spans = {{1.06, 3.01}, {5.02, 7.55}, {8.9, 9.6}};
    struct Case {
        double background, sigma, minT;
        bool stopsInFirstGap;
    };
    // Thin fog throughout; thick fog (1.5 per step) that stops after 4 steps, before the
    // first span at 1.06.
    for (const Case c : {Case{0.2, 1.2, 0.0, false}, Case{3.0, 2.0, 1e-2, true}}) {
        // Inside spans any profile; outside exactly what the grid holds there.
        auto density = [&](const openvdb::Vec3d& p) {
            const double t = timeOf(ray, p);
            for (const Span& s : spans) {
                if (t >= s.t0 && t < s.t1) return c.background + 0.7 + 0.5 * std::sin(3.0 * t);
            }
            return c.background;
        };
        const EmissionAbsorption m = medium(c.sigma, c.background, c.minT);
        forEachRuleAndZeta([&](auto rule, const auto& zeta, const char* name) {
            using RuleT = decltype(rule);
            const std::string what = std::string(name) + " background " + std::to_string(c.background);
            const RayResult whole = marchRay<RuleT>(ray, WholeRay(ray.length), density, zeta, m);
            const RayResult sparse = marchRay<RuleT>(ray, ListSpans(spans), density, zeta, m);
            expectSameResult(sparse, whole, kClosedFormTolerance, what);
            EXPECT_EQ(sparse.terminated, c.stopsInFirstGap) << what;
            if (c.stopsInFirstGap) {
                EXPECT_EQ(sparse.samples, 0u) << what;
            } else {
                EXPECT_LT(sparse.samples, whole.samples) << what;
            }
        });
    }
}

/// The density calls of one march, in order.
template <typename SpansT>
std::vector<openvdb::Vec3d>
recordSamples(const RayLattice& ray, SpansT&& spans)
{
    std::vector<openvdb::Vec3d> at;
    marchRay<RiemannRule>(ray, std::forward<SpansT>(spans), [&](const openvdb::Vec3d& p) {
        at.push_back(p);
        return 0.3;
    }, ExactZeta{}, medium(1.0));
    return at;
}

TEST(RayMarch, SamplesSitAtLatticeMidpointsForEverySpanSource)
{
    struct Case {
        double length, dt;
        std::vector<Span> spans;
    };
    const std::vector<Case> cases = {
        // Dyadic step: the spans start and end exactly on samples (k + 1/2) dt, and the
        // half-open [t0, t1) keeps the one at t0 and drops the one at t1.
        {10.3, 0.25, {{1.125, 2.375}, {4.0, 4.1}, {6.0, 9.0}, {10.2, 10.3}}},
        // A step that does not divide the length, spans off the lattice, the tail left out.
        {7.7, 0.3, {{0.0, 0.31}, {0.95, 3.333}, {5.5, 7.5}}},
    };
    for (const Case& c : cases) {
        const RayLattice ray = makeRay(c.length, c.dt);
        const std::int64_t K = ray.fullSteps();
        const double tailLength = ray.length - double(K) * ray.dt;
        ASSERT_GT(tailLength, 0.0);
        std::vector<double> times;
        for (std::int64_t k = 0; k < K; ++k) times.push_back((double(k) + 0.5) * ray.dt);
        times.push_back(double(K) * ray.dt + 0.5 * tailLength);

        std::vector<openvdb::Vec3d> all, inSpans;
        for (const double t : times) {
            all.push_back(ray.at(t));
            for (const Span& s : c.spans) {
                if (s.t0 <= t && t < s.t1) inSpans.push_back(ray.at(t));
            }
        }
        const std::string what = "length " + std::to_string(c.length) + " dt " + std::to_string(c.dt);
        EXPECT_EQ(recordSamples(ray, WholeRay(ray.length)), all) << what;
        EXPECT_EQ(recordSamples(ray, ListSpans(c.spans)), inSpans) << what;
        EXPECT_LT(inSpans.size(), all.size()) << what;
    }
}

} // namespace ray_march_test
} // namespace zeta
