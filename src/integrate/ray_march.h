#pragma once
/// @file ray_march.h
/// @brief The hot loop: front-to-back integration of one ray over the samples of its lattice.
///
/// Samples sit on one lattice per ray, t_k = (k + offset) * dt (offset 1/2: step midpoints),
/// with t = 0 where the ray enters the volume's support box (or at the eye, if it starts
/// inside). Only the last step, from K*dt to the box exit, is shorter; it is sampled at the
/// same offset within it, with an exact zeta for its real length. The sparse path evaluates
/// the samples that fall in spans and integrates the runs between spans, which see only the
/// background value, in closed form; the dense path evaluates every sample. Skipping never
/// moves a sample.

#include "core/span.h"
#include "integrate/quadrature.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

namespace zeta {

/// @brief A ray clipped to the support box, in the grid's index space.
struct RayLattice {
    openvdb::Vec3d entry;  ///< index position at t = 0
    openvdb::Vec3d dir;    ///< index-space image of the unit world direction (voxels per world unit)
    double length = 0.0;   ///< world length of the ray inside the box
    double dt = 0.0;       ///< world step
    double offset = 0.5;   ///< where in each step its sample sits, in [0, 1)

    std::int64_t fullSteps() const { return std::int64_t(std::floor(length / dt)); }
    openvdb::Vec3d at(double t) const { return entry + dir * t; }
    /// Time of lattice sample k.
    double sampleTime(std::int64_t k) const { return (double(k) + offset) * dt; }
    /// Lattice indices k, clamped to [lo, hi], with t0 <= sampleTime(k) < t1.
    std::pair<std::int64_t, std::int64_t> samplesIn(const Span& s, std::int64_t lo, std::int64_t hi) const
    {
        const auto k0 = std::clamp<std::int64_t>(std::int64_t(std::ceil(s.t0 / dt - offset)), lo, hi);
        const auto k1 = std::clamp<std::int64_t>(std::int64_t(std::ceil(s.t1 / dt - offset)), k0, hi);
        return {k0, k1};
    }
};

/// @brief The emission-absorption medium: sigma_t = sigmaPerValue * value, constant source Le.
struct EmissionAbsorption {
    double sigmaPerValue = 1.0;       ///< extinction per unit density, per world unit
    openvdb::Vec3d Le{1.0};           ///< source radiance L
    double backgroundValue = 0.0;     ///< the density the grid holds outside its nodes
    double minTransmittance = 1e-6;   ///< stop when T falls below; 0 never stops
};

/// @brief What one ray accumulated. Pixel = C + T * I0, alpha accumulated on its own.
struct RayResult {
    openvdb::Vec3d C{0.0};
    double T = 1.0;
    /// 1 - T as a sum of T_i (1 - zeta_i): keeps its relative precision when tiny.
    double alpha = 0.0;
    std::uint64_t samples = 0;  ///< density evaluations
    std::uint64_t spans = 0;
    double spanLength = 0.0;    ///< world length inside spans
    bool terminated = false;

    /// @brief T below this is flushed to 0.
    /// @details What is left adds under 1e-261 to any pixel a float can hold (T * I0, T * L),
    /// but left alone T sinks through the denormal range, where each multiply is several
    /// times slower: with --min-transmittance 0 a ray lingering there rendered 3x slower.
    /// Why a flush here and not the FPU's flush-to-zero/denormals-are-zero in the workers:
    /// no thread state, portable, and denormal voxel values (1e-40f) keep counting, which
    /// denormals-are-zero would read as 0.
    static constexpr double kFlushTransmittance = 1e-300;

    /// One step of value-optical-depth x, opacity 1 - zeta and transmittance zeta.
    template <typename RuleT>
    void addStep(double x, double oneMinusZeta, double zeta, const openvdb::Vec3d& L)
    {
        C += L * (T * RuleT::weight(x, oneMinusZeta));
        alpha += T * oneMinusZeta;
        T *= zeta;
        if (T < kFlushTransmittance) T = 0.0;
    }
};

/// A span source for the dense path: the whole ray, once.
class WholeRay {
public:
    explicit WholeRay(double length) : mLength(length) {}
    std::optional<Span> next()
    {
        if (mDone) return std::nullopt;
        mDone = true;
        return Span{0.0, mLength};
    }

private:
    double mLength;
    bool mDone = false;
};

namespace detail {

/// n consecutive steps of one value in closed form: what n addStep calls would give,
/// stopping where they would stop. Returns true if the ray terminated.
template <typename RuleT, typename ZetaT>
bool
addHomogeneousRun(RayResult& r, std::int64_t n, double x, const ZetaT& zeta, const EmissionAbsorption& m)
{
    if (n <= 0 || x == 0.0) return false;
    const double omz = zeta.oneMinusZeta(x);
    const double logZeta = std::log1p(-omz);  // ln(zeta), -inf for an opaque step
    bool terminated = false;
    if (m.minTransmittance > 0.0 && std::isfinite(logZeta) && logZeta < 0.0) {
        // The first step after which T < minTransmittance, as the stepwise loop finds it.
        const double stop = std::floor(std::log(r.T / m.minTransmittance) / -logZeta) + 1.0;
        if (stop <= double(n)) {
            n = std::int64_t(stop);
            terminated = true;
        }
    }
    const double nOmz = std::isfinite(logZeta) ? -std::expm1(double(n) * logZeta) : 1.0;  // 1 - zeta^n
    // Sum over the run of T zeta^i * weight = T * weight * (1 - zeta^n) / (1 - zeta).
    const double w = RuleT::weight(x, omz) / omz * nOmz;
    r.C += m.Le * (r.T * w);
    r.alpha += r.T * nOmz;
    // zeta^n itself, not 1 - nOmz: that keeps no relative precision once zeta^n is small.
    r.T *= std::exp(double(n) * logZeta);
    if (!std::isfinite(logZeta)) terminated = m.minTransmittance > 0.0;
    return terminated;
}

} // namespace detail

/// @brief Integrate one ray front to back over the lattice samples that its spans cover.
/// @tparam RuleT   RiemannRule or MaxRule: the source term g
/// @tparam ZetaT   TableZeta or ExactZeta: how 1 - zeta is formed
/// @param spans    yields Span{t0, t1} in increasing t (SpanWalker, or WholeRay for dense)
/// @param density  callable: index position -> density
/// @param sigmaDt  m.sigmaPerValue * ray.dt, the optical depth of a full step per unit density
template <typename RuleT, typename ZetaT, typename SpansT, typename DensityF>
RayResult
marchRay(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta,
         const EmissionAbsorption& m)
{
    RayResult r;
    const double dt = ray.dt;
    const double sigmaDt = m.sigmaPerValue * dt;
    const double xBackground = sigmaDt * m.backgroundValue;
    const std::int64_t K = ray.fullSteps();
    const double tailLength = ray.length - double(K) * dt;
    const double tTail = double(K) * dt + ray.offset * tailLength;
    bool tailInSpan = false;
    std::int64_t next = 0;  // first lattice index not yet integrated

    while (auto span = spans.next()) {
        ++r.spans;
        r.spanLength += std::min(span->t1, ray.length) - std::max(span->t0, 0.0);
        tailInSpan = tailInSpan || (span->t0 <= tTail && tTail < span->t1);
        const auto [k0, k1] = ray.samplesIn(*span, next, K);
        if (detail::addHomogeneousRun<RuleT>(r, k0 - next, xBackground, zeta, m)) {
            r.terminated = true;
            return r;
        }
        for (std::int64_t k = k0; k < k1; ++k) {
            const double x = sigmaDt * density(ray.at(ray.sampleTime(k)));
            const double omz = zeta.oneMinusZeta(x);
            r.addStep<RuleT>(x, omz, zeta.zeta(x, omz), m.Le);
            if (r.T < m.minTransmittance) {
                r.samples += std::uint64_t(k - k0 + 1);
                r.terminated = true;
                return r;
            }
        }
        r.samples += std::uint64_t(k1 - k0);
        next = k1;
    }
    if (detail::addHomogeneousRun<RuleT>(r, K - next, xBackground, zeta, m)) {
        r.terminated = true;
        return r;
    }

    // The last, shorter step: its own exact zeta for its real length.
    if (tailLength > 0.0) {
        double value = m.backgroundValue;
        if (tailInSpan) {
            value = density(ray.at(tTail));
            ++r.samples;
        }
        const double x = m.sigmaPerValue * tailLength * value;
        const double omz = -std::expm1(-x);
        r.addStep<RuleT>(x, omz, std::exp(-x), m.Le);
        r.terminated = r.T < m.minTransmittance;
    }
    return r;
}

} // namespace zeta
