/// The slab reference solver (tests/support/slab_reference.h) against what is known exactly:
/// pure absorption, the white furnace, energy conservation, single scattering in the thin
/// limit, the face-swap symmetry, Chandrasekhar's semi-infinite H-function result and
/// self-convergence. The renderer's Monte Carlo integrator is compared with this solver, so
/// the solver is held to much tighter bounds than that comparison needs.

#include "support/slab_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace zeta::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// Round-off bound for identities the discrete system satisfies exactly (white furnace, flux
/// balance): ~1e6 thin layers composed by 20 doublings leave a few hundred ulps at most.
constexpr double kRoundOff = 1e-12;
/// The diamond thin layer's exponential, ((1 - x)/(1 + x))^(2^n) against exp(-tau0/mu): its
/// relative error is ~ (tau0/mu)(delta/mu)^2/12, below 1e-10 for mu >= 0.2 at the defaults.
constexpr double kExtinctionTolerance = 1e-10;
/// The accuracy the solver promises (slab_reference.h), held against self-convergence and the
/// H-function: two orders of magnitude inside the 1e-4 a renderer comparison needs (both
/// checks pass at 1e-7 today; the bound leaves room for compiler and platform differences).
constexpr double kReferenceAccuracy = 1e-6;

SlabProblem
slab(double tau0, double omega, double g, double top, double bottom)
{
    SlabProblem p;
    p.tau0 = tau0;
    p.omega = omega;
    p.g = g;
    p.L_top = top;
    p.L_bottom = bottom;
    return p;
}

/// Chandrasekhar's H-function of isotropic scattering with albedo omega, from the form of its
/// equation that converges for every omega <= 1:
///     1/H(mu) = sqrt(1 - omega) + omega/2 Int_0^1 mu' H(mu') / (mu + mu') dmu',
/// iterated on a fine Gauss grid, then evaluated at any mu by the same form (Nystrom). The map
/// sends (1 + e) H to about (1 - e) H, which at omega = 1 never settles; averaging each iterate
/// with the last removes that mode.
class ChandrasekharH
{
public:
    explicit ChandrasekharH(double omega) : omega_(omega)
    {
        constexpr int kNodes = 400;
        constexpr double kChange = 1e-15; // converged once no node moves by more
        constexpr int kMaxIterations = 10000;
        gaussLegendreUnit(kNodes, x_, w_);
        h_.assign(x_.size(), 1.0);
        for (int it = 0; it < kMaxIterations; ++it) {
            std::vector<double> next(h_.size());
            double change = 0.0;
            for (std::size_t i = 0; i < x_.size(); ++i) {
                next[i] = 0.5 * (h_[i] + (*this)(x_[i]));
                change = std::max(change, std::abs(next[i] - h_[i]));
            }
            h_ = next;
            if (change < kChange) break;
        }
    }
    double operator()(double mu) const
    {
        double s = 0.0;
        for (std::size_t j = 0; j < x_.size(); ++j) s += w_[j] * x_[j] * h_[j] / (mu + x_[j]);
        return 1.0 / (std::sqrt(1.0 - omega_) + 0.5 * omega_ * s);
    }
    /// Int_0^1 H dmu on the grid.
    double moment() const
    {
        double s = 0.0;
        for (std::size_t j = 0; j < x_.size(); ++j) s += w_[j] * h_[j];
        return s;
    }

private:
    double omega_;
    std::vector<double> x_, w_, h_;
};

/// Single scattering of a uniform sky L_top = 1, seen leaving the top face in direction mu:
///     omega Int_0^1 p0(mu, -mu') mu'/(mu + mu') (1 - exp(-tau0 (1/mu + 1/mu'))) dmu',
/// with p0 in closed form: 1/2 for isotropic scattering at any mu, and at mu = 1 (no azimuth
/// dependence) 2 pi p_HG = (1 - g^2) / (2 (1 + g^2 + 2 g mu')^{3/2}) for any g.
double
singleScatteringReflection(double tau0, double omega, double g, double mu)
{
    // Midpoint rule, fine enough for the integrand's layer near mu' = 0 (tau0 wide) to 1e-9.
    constexpr int kPanels = 200000;
    if (g != 0.0 && mu != 1.0) throw std::invalid_argument("closed-form p0 needs g = 0 or mu = 1");
    double s = 0.0;
    for (int k = 0; k < kPanels; ++k) {
        const double m = (k + 0.5) / kPanels;
        const double q = 1.0 + g * g + 2.0 * g * m;
        const double p0 = 0.5 * (1.0 - g * g) / (q * std::sqrt(q));
        s += p0 * m / (mu + m) * -std::expm1(-tau0 * (1.0 / mu + 1.0 / m));
    }
    return omega * s / kPanels;
}

TEST(SlabReference, NonScatteringSlabShowsOnlyTheFarSkyAttenuated)
{
    const SlabProblem p = slab(1.5, 0.0, 0.6, 3.0, 2.0);
    const std::vector<double> mu{1.0, 0.5, 0.2};
    const SlabRadiance r = solveSlab(p, mu);
    for (std::size_t i = 0; i < mu.size(); ++i) {
        const double attenuation = std::exp(-p.tau0 / mu[i]);
        EXPECT_NEAR(r.topUp[i] / (p.L_bottom * attenuation), 1.0, kExtinctionTolerance) << mu[i];
        EXPECT_NEAR(r.bottomDown[i] / (p.L_top * attenuation), 1.0, kExtinctionTolerance) << mu[i];
    }
}

TEST(SlabReference, ConservativeSlabInAUniformSkyIsAWhiteFurnace)
{
    for (double g : {0.0, 0.5, -0.3, 0.8})
        for (double tau0 : {0.3, 5.0}) {
            const SlabRadiance r = solveSlab(slab(tau0, 1.0, g, 1.0, 1.0), {1.0, 0.5, 0.05});
            for (std::size_t i = 0; i < r.mu.size(); ++i) {
                EXPECT_NEAR(r.topUp[i], 1.0, kRoundOff) << "g " << g << " tau0 " << tau0;
                EXPECT_NEAR(r.bottomDown[i], 1.0, kRoundOff) << "g " << g << " tau0 " << tau0;
            }
            for (double node : r.nodeTopUp) EXPECT_NEAR(node, 1.0, kRoundOff) << g;
        }
}

TEST(SlabReference, ConservativeSlabReflectsPlusTransmitsTheIncidentFlux)
{
    for (double g : {0.0, 0.5, 0.8, -0.3})
        for (double tau0 : {0.5, 5.0}) {
            const SlabRadiance r = solveSlab(slab(tau0, 1.0, g, 1.0, 0.0), {1.0});
            EXPECT_NEAR((r.topFlux + r.bottomFlux) / kPi, 1.0, kRoundOff) << g << " " << tau0;
            // Not trivially split: both faces carry a real share of the light.
            EXPECT_GT(r.topFlux, 0.01 * kPi);
            EXPECT_GT(r.bottomFlux, 0.01 * kPi);
        }
    // With absorption the balance must fail by the absorbed share.
    const SlabRadiance lossy = solveSlab(slab(1.0, 0.9, 0.5, 1.0, 0.0), {1.0});
    EXPECT_LT((lossy.topFlux + lossy.bottomFlux) / kPi, 0.9);
}

TEST(SlabReference, ThinSlabMatchesSingleScatteringToSecondOrder)
{
    // The remainder is multiple scattering, O(tau0^2 log^2 tau0): halving tau0 must cut it
    // by about four (the log factors bring it to ~3.5; 3 to 4.5 is allowed), while single
    // scattering itself is O(tau0). An O(tau0) error in the solver would give a ratio of 2;
    // g != 0 tells forward from backward scattering (a swapped phase block fails here).
    struct Case {
        double g, mu;
    };
    for (const Case c : {Case{0.0, 1.0}, Case{0.0, 0.5}, Case{0.6, 1.0}, Case{-0.4, 1.0}}) {
        double previous = 0.0;
        for (double tau0 : {0.02, 0.01, 0.005}) {
            const double exact = slabTopRadiance(slab(tau0, 1.0, c.g, 1.0, 0.0), c.mu);
            const double single = singleScatteringReflection(tau0, 1.0, c.g, c.mu);
            const double remainder = exact - single;
            EXPECT_GT(remainder, 0.0) << "multiple scattering only adds light";
            EXPECT_LT(remainder, 0.5 * tau0 * tau0 * std::pow(std::log(tau0), 2)) << tau0;
            EXPECT_LT(remainder, 0.1 * single) << tau0;
            if (previous > 0.0) {
                EXPECT_GT(previous / remainder, 3.0) << c.g << " " << c.mu << " " << tau0;
                EXPECT_LT(previous / remainder, 4.5) << c.g << " " << c.mu << " " << tau0;
            }
            previous = remainder;
        }
    }
}

TEST(SlabReference, SwappingTopAndBottomSkiesSwapsTheEmergentFields)
{
    const std::vector<double> mu{1.0, 0.7, 0.3};
    const SlabRadiance a = solveSlab(slab(1.3, 0.9, 0.6, 1.0, 0.1), mu);
    const SlabRadiance b = solveSlab(slab(1.3, 0.9, 0.6, 0.1, 1.0), mu);
    for (std::size_t i = 0; i < mu.size(); ++i) {
        EXPECT_NEAR(a.topUp[i], b.bottomDown[i], kRoundOff);
        EXPECT_NEAR(a.bottomDown[i], b.topUp[i], kRoundOff);
    }
    EXPECT_GT(a.bottomDown[0] - a.topUp[0], 0.3) << "the two faces must differ at mu = 1";
    EXPECT_NEAR(a.topFlux, b.bottomFlux, kRoundOff);
}

TEST(SlabReference, ChandrasekharHFunctionHelperMatchesItsTable)
{
    // Chandrasekhar, Radiative Transfer (1950), H-function tables: conservative isotropic
    // H(1) = 2.90781 (to its last printed digit); and the zeroth moment
    // Int_0^1 H dmu = (2/omega)(1 - sqrt(1 - omega)) exactly (to the grid's quadrature error).
    constexpr double kTableDigit = 1e-5;
    constexpr double kMomentAccuracy = 1e-9;
    EXPECT_NEAR(ChandrasekharH(1.0)(1.0), 2.90781, kTableDigit);
    for (double omega : {0.5, 0.8})
        EXPECT_NEAR(ChandrasekharH(omega).moment(), 2.0 / omega * (1.0 - std::sqrt(1.0 - omega)),
                    kMomentAccuracy)
            << omega;
}

TEST(SlabReference, ThickIsotropicSlabReflectsAsTheSemiInfiniteHFunctionPredicts)
{
    // Chandrasekhar: a semi-infinite isotropic medium under a uniform sky L reflects
    // I(0, mu) = L (1 - sqrt(1 - omega) H(mu)). tau0 = 20 at omega = 0.8 (diffusion decay
    // exp(-0.71 tau)) is semi-infinite to ~1e-12.
    constexpr double omega = 0.8;
    SlabSettings fine;
    fine.doublings = 22; // keeps the thin layer at 5e-6 for the thicker slab
    const std::vector<double> mu{1.0, 0.5, 0.1};
    const SlabRadiance r = solveSlab(slab(20.0, omega, 0.0, 1.0, 0.0), mu, fine);
    const ChandrasekharH H(omega);
    for (std::size_t i = 0; i < mu.size(); ++i) {
        const double expected = 1.0 - std::sqrt(1.0 - omega) * H(mu[i]);
        EXPECT_NEAR(r.topUp[i] / expected, 1.0, kReferenceAccuracy) << mu[i];
    }
}

TEST(SlabReference, ExactDirectionAtAnOrdinateEqualsTheNodalRadiance)
{
    SlabSettings s;
    s.directions = 16;
    const SlabRadiance nodes = solveSlab(slab(2.0, 0.95, 0.7, 1.0, 0.3), {}, s);
    const std::vector<double> atNodes{nodes.nodeMu[3], nodes.nodeMu[15]};
    const SlabRadiance r = solveSlab(slab(2.0, 0.95, 0.7, 1.0, 0.3), atNodes, s);
    EXPECT_NEAR(r.topUp[0], nodes.nodeTopUp[3], kRoundOff);
    EXPECT_NEAR(r.topUp[1], nodes.nodeTopUp[15], kRoundOff);
    EXPECT_NEAR(r.bottomDown[0], nodes.nodeBottomDown[3], kRoundOff);
}

TEST(SlabReference, AzimuthalAverageMatchesTheEllipticIntegralClosedForm)
{
    // The trapezoid rule is exact to round-off here; the bound is std::comp_ellint_2's accuracy.
    constexpr double kEllipticAccuracy = 1e-12;
    // Int_0^2pi (a - b cos phi)^-3/2 dphi = 4 E(k) / ((a - b) sqrt(a + b)), k^2 = 2b/(a + b).
    for (double g : {0.8, -0.5, 0.2})
        for (double mu : {0.0, 0.3, 0.9})
            for (double muPrime : {-0.7, 0.1, 0.95}) {
                const double a = 1.0 + g * g - 2.0 * g * mu * muPrime;
                const double b =
                    std::abs(2.0 * g) * std::sqrt((1 - mu * mu) * (1 - muPrime * muPrime));
                const double closed = (1.0 - g * g) / (4.0 * kPi) * 4.0 *
                                      std::comp_ellint_2(std::sqrt(2.0 * b / (a + b))) /
                                      ((a - b) * std::sqrt(a + b));
                EXPECT_NEAR(hgAzimuthalAverage(g, mu, muPrime, 256) / closed, 1.0,
                            kEllipticAccuracy);
            }
}

TEST(SlabReference, DoublingDirectionsAndLayersMovesTheAnswerByLessThan1e6)
{
    SlabSettings fine;
    fine.directions = 64;
    fine.doublings = 21;
    const std::vector<double> mu{1.0, 0.5, 0.1};
    for (const SlabProblem& p : {slab(5.0, 1.0, 0.8, 1.0, 0.0), slab(5.0, 0.9, 0.8, 1.0, 1.0),
                                 slab(1.0, 0.99, -0.8, 0.0, 1.0)}) {
        const SlabRadiance coarse = solveSlab(p, mu), refined = solveSlab(p, mu, fine);
        for (std::size_t i = 0; i < mu.size(); ++i) {
            EXPECT_NEAR(coarse.topUp[i] / refined.topUp[i], 1.0, kReferenceAccuracy) << mu[i];
            EXPECT_NEAR(coarse.bottomDown[i] / refined.bottomDown[i], 1.0, kReferenceAccuracy);
        }
    }
}

TEST(SlabReference, RejectsInputsOutsideTheModel)
{
    EXPECT_THROW(solveSlab(slab(0.0, 0.5, 0.0, 1, 1), {1.0}), std::invalid_argument);
    EXPECT_THROW(solveSlab(slab(1.0, 1.1, 0.0, 1, 1), {1.0}), std::invalid_argument);
    EXPECT_THROW(solveSlab(slab(1.0, 0.5, 1.0, 1, 1), {1.0}), std::invalid_argument);
    EXPECT_THROW(solveSlab(slab(1.0, 0.5, 0.0, 1, 1), {0.0}), std::invalid_argument);
    EXPECT_THROW(solveSlab(slab(1.0, 0.5, 0.0, 1, 1), {1.5}), std::invalid_argument);
}

} // namespace
} // namespace zeta::test
