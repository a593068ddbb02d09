#pragma once
/// @file slab_reference.h
/// @brief An independent radiative-transfer reference: a homogeneous, laterally infinite
/// plane-parallel slab in a uniform sky, solved by discrete ordinates and adding–doubling.
///
/// What is solved: the azimuth-averaged (m = 0 Fourier mode) transfer equation
///     mu dI(tau, mu)/dtau = I(tau, mu) - S(tau, mu),
///     S(tau, mu) = omega * Int_{-1}^{1} p0(mu, mu') I(tau, mu') dmu',
/// tau the optical depth measured down from the top face (0 <= tau <= tau0), mu the cosine
/// from the upward normal (mu > 0 up-going). p0(mu, mu') = Int_0^{2pi} p dphi is the azimuthal
/// average of the Henyey–Greenstein phase function p = (1 - g^2) / (4 pi (1 + g^2 - 2 g
/// cos Theta)^{3/2}), normalized to 1 over the sphere. The top face is lit by an isotropic
/// radiance L_top over its whole hemisphere, the bottom face by L_bottom; with azimuth-free
/// illumination the m = 0 mode is the whole answer (no approximation).
///
/// Units: tau0 is dimensionless; radiances come out in the unit of L_top and L_bottom;
/// fluxes are hemispheric, 2 pi Int I mu dmu (radiance unit x sr), so the incident flux of an
/// isotropic sky L is pi L.
///
/// Method: double-Gauss ordinates (Gauss–Legendre on each hemisphere); p0 by the trapezoid
/// rule in phi (spectrally accurate, the integrand is periodic and analytic); the nodal phase
/// matrix scaled symmetrically (d_i P_ij d_j) so that its weighted rows and columns both sum
/// to 1: a conservative slab then conserves flux and a uniform sky gives a uniform field to
/// round-off. A thin layer tau0 / 2^doublings is set up by the diamond (second-order) scheme
/// and doubled `doublings` times (van de Hulst's and Hansen's adding–doubling): stable for
/// any tau0 and direct in omega (no source iteration, so omega = 1 is no slower or worse).
/// Radiance in an exact direction mu, not just at a node, is the method of source-function
/// integration: mu is carried through the doubling as an extra ordinate of zero quadrature
/// weight, so it takes its source from the nodal field by the phase integral and gives
/// nothing back; its row is the formal solution along mu for that source.
///
/// Accuracy (checked in tests/integrate/slab_reference_test.cpp against doubled directions
/// and layers, closed forms and Chandrasekhar's H-function): better than 1e-6 relative with
/// the defaults for tau0 <= 20, omega in [0, 1], |g| <= 0.8, mu in [0.05, 1]. Grazing mu
/// (mu << 0.05) and |g| -> 1 need more directions; the thin layer must stay << the smallest
/// mu wanted (tau0 / 2^doublings ~ 1e-5 at the defaults for tau0 = 10).

#include <vector>

namespace zeta::test {

/// The slab and its sky.
struct SlabProblem {
    double tau0 = 1.0;     ///< vertical optical thickness, > 0
    double omega = 1.0;    ///< single-scattering albedo, in [0, 1]
    double g = 0.0;        ///< Henyey–Greenstein asymmetry, in (-1, 1)
    double L_top = 0.0;    ///< isotropic radiance falling on the top face (tau = 0)
    double L_bottom = 0.0; ///< isotropic radiance falling on the bottom face (tau = tau0)
};

/// Discretization; the defaults meet the accuracy stated above.
struct SlabSettings {
    int directions = 32;     ///< Gauss–Legendre ordinates per hemisphere
    int doublings = 20;      ///< the slab is 2^doublings identical layers
    int azimuthPoints = 256; ///< trapezoid points in phi for p0(mu, mu')
};

/// Emergent radiances and fluxes.
struct SlabRadiance {
    std::vector<double> mu;         ///< the exact directions asked for, in (0, 1]
    std::vector<double> topUp;      ///< I(0, +mu): leaving the top face, seen from above
    std::vector<double> bottomDown; ///< I(tau0, -mu): leaving the bottom face, seen from below
    std::vector<double> nodeMu;     ///< the Gauss ordinates on (0, 1)
    std::vector<double> nodeWeight; ///< their weights (sum 1)
    std::vector<double> nodeTopUp;  ///< topUp at the ordinates
    std::vector<double> nodeBottomDown;
    double topFlux = 0.0;    ///< flux leaving the top face, 2 pi Sum w mu I
    double bottomFlux = 0.0; ///< flux leaving the bottom face
};

/// Solves @a problem; emergent radiances at each of @a mu (cosines from the outward normal of
/// the face the light leaves by, each in (0, 1]; mu = 1 looks straight down at the top face).
/// Throws std::invalid_argument for inputs out of range.
SlabRadiance solveSlab(const SlabProblem& problem, const std::vector<double>& mu,
                       const SlabSettings& settings = {});

/// I(0, +mu): the radiance leaving the top face in direction cosine @a mu.
double slabTopRadiance(const SlabProblem& problem, double mu, const SlabSettings& settings = {});

/// I(tau0, -mu): the radiance leaving the bottom face in direction cosine @a mu.
double slabBottomRadiance(const SlabProblem& problem, double mu, const SlabSettings& settings = {});

/// p0(mu, mu') = Int_0^{2pi} p_HG(mu mu' + sqrt((1-mu^2)(1-mu'^2)) cos phi) dphi, by the
/// trapezoid rule with @a azimuthPoints points; mu, mu' in [-1, 1].
double hgAzimuthalAverage(double g, double mu, double muPrime, int azimuthPoints);

/// Gauss–Legendre nodes @a x and weights @a w of order @a n on (0, 1) (weights sum to 1).
void gaussLegendreUnit(int n, std::vector<double>& x, std::vector<double>& w);

} // namespace zeta::test
