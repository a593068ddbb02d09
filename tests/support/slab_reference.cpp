#include "support/slab_reference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace zeta::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Newton's step on a Legendre root below which the root is exact to a few ulps.
constexpr double kRootStep = 1e-15;
/// Weighted row sums of the scaled phase matrix within this of 1 count as normalized: a few
/// ulps, the level at which flux conservation is then exact to round-off.
constexpr double kRowSumTolerance = 1e-15;
/// The symmetric scaling converges in ~30 steps (raw rows are off by 4e-9 at N = 32, g = 0.8,
/// by 2e-2 at g = 0.95); the cap only guards against looping forever.
constexpr int kMaxScalingSteps = 200;

/// A dense square matrix, row-major.
class Matrix
{
public:
    explicit Matrix(int n, double diagonal = 0.0) : n_(n), a_(std::size_t(n) * n, 0.0)
    {
        for (int i = 0; i < n; ++i) (*this)(i, i) = diagonal;
    }
    int size() const { return n_; }
    double& operator()(int i, int j) { return a_[std::size_t(i) * n_ + j]; }
    double operator()(int i, int j) const { return a_[std::size_t(i) * n_ + j]; }

private:
    int n_;
    std::vector<double> a_;
};

Matrix
operator*(const Matrix& x, const Matrix& y)
{
    const int n = x.size();
    Matrix z(n);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
            const double xik = x(i, k);
            if (xik == 0.0) continue;
            for (int j = 0; j < n; ++j) z(i, j) += xik * y(k, j);
        }
    return z;
}

Matrix
combine(const Matrix& x, double a, const Matrix& y, double b)
{
    Matrix z(x.size());
    for (int i = 0; i < x.size(); ++i)
        for (int j = 0; j < x.size(); ++j) z(i, j) = a * x(i, j) + b * y(i, j);
    return z;
}

/// A^{-1} B by Gaussian elimination with partial pivoting. The matrices solved here are
/// identity plus a small or contractive part (E + h, E - R R), so they are well conditioned.
Matrix
solve(Matrix a, Matrix b)
{
    const int n = a.size();
    for (int c = 0; c < n; ++c) {
        int pivot = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(a(r, c)) > std::abs(a(pivot, c))) pivot = r;
        if (a(pivot, c) == 0.0) throw std::runtime_error("slab reference: singular matrix");
        if (pivot != c)
            for (int j = 0; j < n; ++j) {
                std::swap(a(c, j), a(pivot, j));
                std::swap(b(c, j), b(pivot, j));
            }
        for (int r = c + 1; r < n; ++r) {
            const double f = a(r, c) / a(c, c);
            if (f == 0.0) continue;
            for (int j = c; j < n; ++j) a(r, j) -= f * a(c, j);
            for (int j = 0; j < n; ++j) b(r, j) -= f * b(c, j);
        }
    }
    for (int c = n - 1; c >= 0; --c)
        for (int j = 0; j < n; ++j) {
            double s = b(c, j);
            for (int k = c + 1; k < n; ++k) s -= a(c, k) * b(k, j);
            b(c, j) = s / a(c, c);
        }
    return b;
}

/// Ordinates: the N Gauss nodes first, then the asked-for directions with weight 0.
struct Ordinates {
    int nodes = 0;
    std::vector<double> mu, w;
};

/// p0 between ordinate i and node j, same hemisphere (same) and opposite (opposite); the
/// columns of the zero-weight directions stay 0, they never scatter into anything.
struct PhaseBlocks {
    Matrix same, opposite;
};

PhaseBlocks
phaseBlocks(const Ordinates& o, double g, int azimuthPoints)
{
    const int n = int(o.mu.size()), N = o.nodes;
    PhaseBlocks p{Matrix(n), Matrix(n)};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < N; ++j) {
            p.same(i, j) = hgAzimuthalAverage(g, o.mu[i], o.mu[j], azimuthPoints);
            p.opposite(i, j) = hgAzimuthalAverage(g, o.mu[i], -o.mu[j], azimuthPoints);
        }
    // The nodal block is symmetric; scale it to D P D (symmetric Sinkhorn) so its weighted
    // rows sum to 1 (a uniform field is a solution at omega = 1) and so do its columns (the
    // scattered power equals the removed power: flux conservation), keeping reciprocity.
    std::vector<double> d(std::size_t(N), 1.0);
    for (int step = 0; step < kMaxScalingSteps; ++step) {
        double worst = 0.0;
        std::vector<double> next(d.size());
        for (int i = 0; i < N; ++i) {
            double sum = 0.0;
            for (int j = 0; j < N; ++j) sum += o.w[j] * (p.same(i, j) + p.opposite(i, j)) * d[j];
            worst = std::max(worst, std::abs(d[i] * sum - 1.0));
            next[i] = std::sqrt(d[i] / sum);
        }
        if (worst < kRowSumTolerance) break;
        d = std::move(next);
    }
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            p.same(i, j) *= d[i] * d[j];
            p.opposite(i, j) *= d[i] * d[j];
        }
    // A zero-weight direction only receives: its row takes the nodes' column scaling and is
    // then normalized alone, so it sees a uniform field as uniform, and a direction that falls
    // on a node gets that node's row exactly (sum_j w_j P_ij d_j = 1/d_i there).
    for (int i = N; i < n; ++i) {
        double sum = 0.0;
        for (int j = 0; j < N; ++j) sum += o.w[j] * (p.same(i, j) + p.opposite(i, j)) * d[j];
        for (int j = 0; j < N; ++j) {
            p.same(i, j) *= d[j] / sum;
            p.opposite(i, j) *= d[j] / sum;
        }
    }
    return p;
}

/// Reflection R and transmission T of a layer, acting on intensity vectors at the ordinates
/// (weights included); a homogeneous layer is the same seen from either face. T is held as
/// its loss Tl = E - T: T of a thin layer is the identity to 1e-6, and carrying E - T keeps
/// the digits that matter, so a million-layer stack still conserves energy to round-off.
struct Layer {
    Matrix R, Tl;
};

/// The diamond-scheme layer of thickness delta: with a = delta M^-1 (E - omega P_same W),
/// b = delta M^-1 omega P_opp W, h = (a - b)/2, k = (a + b)/2, X_h = (E+h)^-1, X_k = (E+k)^-1
/// the scheme gives R = X_h - X_k = X_h b X_k and T = X_h + X_k - E, i.e. Tl = h X_h + k X_k:
/// both products of small matrices, no differences of near-identities. The diamond rule
/// conserves the discrete flux exactly and is second order in delta.
Layer
thinLayer(const Ordinates& o, const PhaseBlocks& p, double omega, double delta)
{
    const int n = int(o.mu.size());
    Matrix h(n), k(n), b(n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double scale = delta / o.mu[i];
            const double a = scale * ((i == j ? 1.0 : 0.0) - omega * p.same(i, j) * o.w[j]);
            b(i, j) = scale * omega * p.opposite(i, j) * o.w[j];
            h(i, j) = 0.5 * (a - b(i, j));
            k(i, j) = 0.5 * (a + b(i, j));
        }
    const Matrix identity(n, 1.0);
    const Matrix xh = solve(combine(identity, 1.0, h, 1.0), identity);
    const Matrix xk = solve(combine(identity, 1.0, k, 1.0), identity);
    return {xh * b * xk, combine(h * xh, 1.0, k * xk, 1.0)};
}

/// Two identical layers stacked. G = (E - R R)^-1 R R sums the inter-reflections between
/// them (Gamma = E + G); R2 = R + T R Gamma T, T2 = T Gamma T, so
/// Tl2 = 2 Tl - Tl Tl - T G T.
Layer
doubled(const Layer& l)
{
    const int n = l.R.size();
    const Matrix identity(n, 1.0);
    const Matrix rr = l.R * l.R;
    const Matrix G = solve(combine(identity, 1.0, rr, -1.0), rr);
    const Matrix T = combine(identity, 1.0, l.Tl, -1.0);
    const Matrix gt = G * T;
    const Matrix lossIn = combine(l.Tl, 2.0, l.Tl * l.Tl, -1.0);
    return {combine(l.R, 1.0, (T * l.R) * combine(T, 1.0, gt, 1.0), 1.0),
            combine(lossIn, 1.0, T * gt, -1.0)};
}

void
check(bool ok, const char* what)
{
    if (!ok) throw std::invalid_argument(std::string("slab reference: ") + what);
}

} // namespace

void
gaussLegendreUnit(int n, std::vector<double>& x, std::vector<double>& w)
{
    x.assign(std::size_t(n), 0.0);
    w.assign(std::size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
        double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (double step = 1.0; std::abs(step) > kRootStep;) {
            double p0 = 1.0, p1 = t; // Legendre recurrence to P_n(t), then P_n'(t)
            for (int k = 2; k <= n; ++k) {
                const double pk = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = pk;
            }
            dp = n * (t * p1 - p0) / (t * t - 1.0);
            step = p1 / dp;
            t -= step;
        }
        x[std::size_t(n - 1 - i)] = 0.5 * (1.0 + t); // ascending on (0, 1)
        w[std::size_t(n - 1 - i)] = 1.0 / ((1.0 - t * t) * dp * dp);
    }
}

double
hgAzimuthalAverage(double g, double mu, double muPrime, int azimuthPoints)
{
    const double c = mu * muPrime;
    const double s = std::sqrt(std::max(0.0, (1.0 - mu * mu) * (1.0 - muPrime * muPrime)));
    const double norm = (1.0 - g * g) / (4.0 * kPi);
    double sum = 0.0;
    for (int k = 0; k < azimuthPoints; ++k) {
        const double cosTheta = c + s * std::cos(2.0 * kPi * k / azimuthPoints);
        const double q = 1.0 + g * g - 2.0 * g * cosTheta;
        sum += norm / (q * std::sqrt(q));
    }
    return sum * (2.0 * kPi / azimuthPoints);
}

SlabRadiance
solveSlab(const SlabProblem& problem, const std::vector<double>& mu, const SlabSettings& settings)
{
    check(problem.tau0 > 0.0 && std::isfinite(problem.tau0), "tau0 must be finite and > 0");
    check(problem.omega >= 0.0 && problem.omega <= 1.0, "omega must be in [0, 1]");
    check(std::abs(problem.g) < 1.0, "g must be in (-1, 1)");
    check(settings.directions >= 1 && settings.azimuthPoints >= 1,
          "directions and azimuthPoints must be >= 1");
    check(settings.doublings >= 0 && settings.doublings <= 60, "doublings must be in [0, 60]");
    for (double m : mu) check(m > 0.0 && m <= 1.0, "every mu must be in (0, 1]");

    Ordinates o;
    o.nodes = settings.directions;
    gaussLegendreUnit(o.nodes, o.mu, o.w);
    SlabRadiance out;
    out.mu = mu;
    out.nodeMu = o.mu;
    out.nodeWeight = o.w;
    o.mu.insert(o.mu.end(), mu.begin(), mu.end());
    o.w.resize(o.mu.size(), 0.0);

    const PhaseBlocks p = phaseBlocks(o, problem.g, settings.azimuthPoints);
    Layer slab = thinLayer(o, p, problem.omega, std::ldexp(problem.tau0, -settings.doublings));
    for (int k = 0; k < settings.doublings; ++k) slab = doubled(slab);

    // Isotropic skies: the incident vectors are constant, so each emergent value is a row sum.
    const auto N = std::size_t(o.nodes);
    for (int i = 0; i < slab.R.size(); ++i) {
        double r = 0.0, t = 1.0; // T = E - Tl
        for (int j = 0; j < slab.R.size(); ++j) {
            r += slab.R(i, j);
            t -= slab.Tl(i, j);
        }
        const bool node = std::size_t(i) < N;
        const double up = problem.L_top * r + problem.L_bottom * t;
        const double down = problem.L_top * t + problem.L_bottom * r;
        (node ? out.nodeTopUp : out.topUp).push_back(up);
        (node ? out.nodeBottomDown : out.bottomDown).push_back(down);
    }
    for (std::size_t i = 0; i < N; ++i) {
        out.topFlux += 2.0 * kPi * out.nodeWeight[i] * out.nodeMu[i] * out.nodeTopUp[i];
        out.bottomFlux += 2.0 * kPi * out.nodeWeight[i] * out.nodeMu[i] * out.nodeBottomDown[i];
    }
    return out;
}

double
slabTopRadiance(const SlabProblem& problem, double mu, const SlabSettings& settings)
{
    return solveSlab(problem, {mu}, settings).topUp[0];
}

double
slabBottomRadiance(const SlabProblem& problem, double mu, const SlabSettings& settings)
{
    return solveSlab(problem, {mu}, settings).bottomDown[0];
}

} // namespace zeta::test
