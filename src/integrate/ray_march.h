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

#include "integrate/lattice_walk.h"
#include "integrate/quadrature.h"
#include "integrate/ray_aovs.h"
#include "integrate/spectrum.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace zeta {

/// @brief The emission-absorption medium: sigma_t = sigmaPerValue * value, constant source Le.
struct EmissionAbsorption {
    double sigmaPerValue = 1.0;       ///< extinction per unit density, per world unit
    openvdb::Vec3d Le{1.0};           ///< source radiance L
    double backgroundValue = 0.0;     ///< the density the grid holds outside its nodes
    double minTransmittance = 1e-6;   ///< stop when T falls below; 0 never stops
};

/// @brief What the medium holds at one sample, per world unit.
/// @details Each step adds g = (Lscatter + Lsource) * weight + j * emissionWeight (the rule's,
/// quadrature.h): Lscatter and Lsource are radiances (the source per unit extinction), j an
/// emission coefficient, which stays finite where the extinction is zero.
template <typename SpectrumT>
struct MediumSample {
    SpectrumT sigmaT = SpectrumT(0.0); ///< extinction
    openvdb::Vec3d Lscatter{0.0};      ///< in-scattered radiance: lights and ambient
    openvdb::Vec3d Lsource{0.0};       ///< a constant source radiance
    openvdb::Vec3d j{0.0};             ///< emission per world unit
    const openvdb::Vec3d* perLight = nullptr;  ///< Lscatter light by light (AOVs only)
};

/// @brief Which MediumSample terms a medium fills, known at compile time so the march
/// forms only those: a medium derives from SourceTerms<scatter, source, emission>.
template <bool Scatter, bool Source, bool Emission>
struct SourceTerms {
    static constexpr bool kScatter = Scatter;   ///< Lscatter (lights, ambient)
    static constexpr bool kSource = Source;     ///< Lsource (constant radiance)
    static constexpr bool kEmission = Emission; ///< j (emission coefficient)
};

/// @brief What one ray accumulated. Pixel = C + T * I0, alpha accumulated on its own.
/// @tparam SpectrumT double (grey medium) or Vec3d (per channel), see spectrum.h
template <typename SpectrumT>
struct BasicRayResult {
    openvdb::Vec3d C{0.0};
    SpectrumT T{1.0};
    /// 1 - T as a sum of T_i (1 - zeta_i): keeps its relative precision when tiny.
    SpectrumT alpha{0.0};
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

    /// One grey step of value-optical-depth x, opacity 1 - zeta and transmittance zeta
    /// (the linear and cell rules' update).
    template <typename RuleT>
    void addStep(double x, double oneMinusZeta, double zeta, const openvdb::Vec3d& L)
    {
        C += L * (T * RuleT::weight(x, oneMinusZeta));
        alpha += T * oneMinusZeta;
        T *= zeta;
        flushBelow(T, kFlushTransmittance);
    }
};
using RayResult = BasicRayResult<double>;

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

/// The source g of one step, split into its emission and scattering parts.
template <typename RuleT, typename MediumT, typename SpectrumT>
ZETA_HOT_INLINE void
stepSource(const MediumSample<SpectrumT>& m, const SpectrumT& x, const SpectrumT& omz, double dt,
           openvdb::Vec3d& gEmission, openvdb::Vec3d& gScatter, SpectrumT& w)
{
    if constexpr (MediumT::kScatter || MediumT::kSource) {
        w = perChannel(x, omz, [](double xc, double oc) { return RuleT::weight(xc, oc); });
    }
    if constexpr (MediumT::kScatter) gScatter = m.Lscatter * w;
    if constexpr (MediumT::kSource) gEmission = m.Lsource * w;
    if constexpr (MediumT::kEmission) {
        gEmission += m.j * perChannel(x, omz, [dt](double xc, double oc) { return RuleT::emissionWeight(xc, oc, dt); });
    }
}

/// One step of length dt with the medium sample m: what integrateRay adds per sample.
template <typename RuleT, typename MediumT, typename SpectrumT, typename AovT>
ZETA_HOT_INLINE void
addSample(BasicRayResult<SpectrumT>& r, const MediumSample<SpectrumT>& m, const SpectrumT& x, const SpectrumT& omz,
          const SpectrumT& zeta, double t, double dt, AovT& aov)
{
    openvdb::Vec3d gEmission(0.0), gScatter(0.0);
    SpectrumT w(0.0);
    stepSource<RuleT, MediumT>(m, x, omz, dt, gEmission, gScatter, w);
    const SpectrumT T0 = r.T;
    r.C += (gEmission + gScatter) * T0;
    r.alpha += T0 * omz;
    r.T *= zeta;
    flushBelow(r.T, BasicRayResult<SpectrumT>::kFlushTransmittance);
    if constexpr (AovT::kEnabled) {
        aov.emission += gEmission * T0;
        aov.scatter += gScatter * T0;
        if constexpr (MediumT::kScatter) {
            if (m.perLight) {
                const openvdb::Vec3d Tw = toRgb(SpectrumT(T0 * w));
                for (std::size_t l = 0; l < aov.scatterPerLight.size(); ++l) aov.scatterPerLight[l] += m.perLight[l] * Tw;
            }
        }
        aov.attenuate(t, dt, t + 0.5 * dt, meanChannel(T0), meanChannel(r.T));
        if (aov.recordSteps) {
            aov.addStep(t, dt, gEmission, gScatter, meanChannel(omz), [&](std::size_t l) {
                if constexpr (MediumT::kScatter) {
                    if (m.perLight) return openvdb::Vec3d(m.perLight[l] * toRgb(w));
                }
                return openvdb::Vec3d(0.0);
            });
        }
    }
}

/// Sample k of @a ray: the medium there and its step added; true if T fell below
/// @a minTransmittance (the march stops after it).
template <typename RuleT, typename MediumT, typename ZetaT, typename AovT>
ZETA_HOT_INLINE bool
marchSample(BasicRayResult<typename MediumT::Spectrum>& r, MediumT& medium, const RayLattice& ray, std::int64_t k,
            const ZetaT& zeta, double minTransmittance, AovT& aov)
{
    using SpectrumT = typename MediumT::Spectrum;
    const double dt = ray.dt;
    const MediumSample<SpectrumT> m = medium(ray.at(ray.sampleTime(k)));
    const SpectrumT x = m.sigmaT * dt;
    SpectrumT omz, z;
    stepChannels(zeta, x, omz, z);
    addSample<RuleT, MediumT>(r, m, x, omz, z, double(k) * dt, dt, aov);
    return maxChannel(r.T) < minTransmittance;
}

/// n consecutive steps of one medium sample in closed form: what n addSample calls would
/// give, stopping where they would stop. Returns true if the ray terminated.
template <typename RuleT, typename MediumT, typename SpectrumT, typename ZetaT, typename AovT>
bool
addHomogeneousRun(BasicRayResult<SpectrumT>& r, std::int64_t n, const MediumSample<SpectrumT>& m, double t,
                  double dt, const ZetaT& zeta, double minTransmittance, AovT& aov)
{
    const SpectrumT x = m.sigmaT * dt;
    if (n <= 0 || maxChannel(x) == 0.0) return false;
    const SpectrumT omz = perChannel(x, [&](double xc) { return zeta.oneMinusZeta(xc); });
    const SpectrumT logZeta = perChannel(omz, [](double oc) { return std::log1p(-oc); });  // ln(zeta), -inf if opaque
    bool terminated = false;
    const bool opaque = !std::isfinite(minChannel(logZeta));
    if (minTransmittance > 0.0 && !opaque && maxChannel(logZeta) < 0.0) {
        // The first step after which every channel of T < minTransmittance, as the stepwise
        // loop finds it: the slowest channel decides.
        const SpectrumT stops = perChannel(r.T, logZeta, [&](double Tc, double lz) {
            return Tc < minTransmittance ? 0.0 : std::floor(std::log(Tc / minTransmittance) / -lz) + 1.0;
        });
        const double stop = std::max(1.0, maxChannel(stops));
        if (stop <= double(n)) {
            n = std::int64_t(stop);
            terminated = true;
        }
    }
    // Sum over the run of T zeta^i * weight = T * weight * (1 - zeta^n) / (1 - zeta).
    const double nd = double(n);
    const SpectrumT nOmz = perChannel(logZeta, [nd](double lz) {
        return std::isfinite(lz) ? -std::expm1(nd * lz) : 1.0;  // 1 - zeta^n
    });
    const SpectrumT series = perChannel(nOmz, omz, [](double no, double oc) { return no / oc; });
    openvdb::Vec3d gEmission(0.0), gScatter(0.0);
    SpectrumT w(0.0);
    stepSource<RuleT, MediumT>(m, x, omz, dt, gEmission, gScatter, w);
    const SpectrumT T0 = r.T;
    const SpectrumT Tseries = T0 * series;
    r.C += (gEmission + gScatter) * Tseries;
    r.alpha += T0 * nOmz;
    // zeta^n itself, not 1 - nOmz: that keeps no relative precision once zeta^n is small.
    r.T *= perChannel(logZeta, [nd](double lz) { return std::exp(nd * lz); });
    flushBelow(r.T, BasicRayResult<SpectrumT>::kFlushTransmittance);
    if constexpr (AovT::kEnabled) {
        aov.emission += gEmission * Tseries;
        aov.scatter += gScatter * Tseries;
        // The opacity of an exponential run sits at its centroid, 1/k - L e^(-kL) / (1 - e^(-kL)),
        // which tends to L/2 as the run thins; below kThinRunDepth the formula would cancel.
        constexpr double kThinRunDepth = 1e-6;
        const double length = nd * dt, k = meanChannel(x) / dt;
        const double centre = k * length > kThinRunDepth
                                  ? 1.0 / k - length * std::exp(-k * length) / -std::expm1(-k * length)
                                  : 0.5 * length;
        aov.attenuate(t, length, t + centre, meanChannel(T0), meanChannel(r.T));
        if (aov.recordSteps) {
            // A run's medium is the background: lights that meet a non-zero one walk whole rays.
            aov.addStep(t, length, openvdb::Vec3d(gEmission * series), openvdb::Vec3d(gScatter * series),
                        meanChannel(nOmz), [](std::size_t) { return openvdb::Vec3d(0.0); });
        }
    }
    if (opaque) terminated = minTransmittance > 0.0;
    return terminated;
}

/// The grey form the unit tests pin: a run of value-optical-depth x with source m.Le.
template <typename RuleT, typename ZetaT>
bool
addHomogeneousRun(RayResult& r, std::int64_t n, double x, const ZetaT& zeta, const EmissionAbsorption& m)
{
    // A run of depth x per step is one of sigma_t = x over unit steps.
    const MediumSample<double> sample{x, openvdb::Vec3d(0.0), m.Le};
    NoAovs none;
    return addHomogeneousRun<RuleT, SourceTerms<false, true, false>>(r, n, sample, 0.0, 1.0, zeta, m.minTransmittance,
                                                                     none);
}

} // namespace detail

/// @brief Integrate one ray front to back over the lattice samples that its spans cover.
/// @tparam RuleT   RiemannRule or MaxRule: the source term g
/// @param spans    yields Span{t0, t1} in increasing t (SpanWalker, or WholeRay for dense)
/// @param medium   the medium concept: `using Spectrum`; derives from SourceTerms (which
///                 MediumSample terms it fills); MediumSample<Spectrum>
///                 operator()(index position) at a sample; background() for the gaps between
///                 spans, which must be homogeneous (the renderer walks whole rays otherwise)
/// @param zeta     TableZeta: how 1 - zeta is formed
/// @param aov      NoAovs, or a RayAovs reset for this ray
template <typename RuleT, typename SpansT, typename MediumT, typename ZetaT, typename AovT = NoAovs>
BasicRayResult<typename MediumT::Spectrum>
integrateRay(const RayLattice& ray, SpansT&& spans, MediumT& medium, const ZetaT& zeta, double minTransmittance,
             AovT&& aov = AovT{})
{
    using SpectrumT = typename MediumT::Spectrum;
    BasicRayResult<SpectrumT> r;
    const double dt = ray.dt;
    const MediumSample<SpectrumT> background = medium.background();
    auto onSpan = [&](const Span& span) {
        ++r.spans;
        r.spanLength += std::min(span.t1, ray.length) - std::max(span.t0, 0.0);
        return false;
    };
    auto onGap = [&](std::int64_t first, std::int64_t count) {
        return detail::addHomogeneousRun<RuleT, MediumT>(r, count, background, double(first) * dt, dt, zeta,
                                                         minTransmittance, aov);
    };
    auto onSamples = [&](std::int64_t k0, std::int64_t k1) {
        // A medium that marches whole runs (in SIMD) does; the AOVs need every sample here.
        if constexpr (!std::remove_cvref_t<AovT>::kEnabled &&
                      requires { medium.template marchSamples<RuleT>(ray, k0, k1, zeta, minTransmittance, r); }) {
            return medium.template marchSamples<RuleT>(ray, k0, k1, zeta, minTransmittance, r);
        } else {
            for (std::int64_t k = k0; k < k1; ++k) {
                if (detail::marchSample<RuleT>(r, medium, ray, k, zeta, minTransmittance, aov)) {
                    r.samples += std::uint64_t(k - k0 + 1);
                    return true;
                }
            }
            r.samples += std::uint64_t(k1 - k0);
            return false;
        }
    };
    const LatticeEnd end = walkLattice(ray, spans, onSpan, onGap, onSamples);
    if (end.stopped) {
        r.terminated = true;
        return r;
    }
    const std::int64_t K = end.fullSteps;
    const double tailLength = end.tailLength, tTail = end.tTail;
    const bool tailInSpan = end.tailInSpan;

    // The last, shorter step: its own exact zeta for its real length.
    if (tailLength > 0.0) {
        MediumSample<SpectrumT> m = background;
        if (tailInSpan) {
            m = medium(ray.at(tTail));
            ++r.samples;
        }
        const SpectrumT x = m.sigmaT * tailLength;
        const SpectrumT omz = perChannel(x, [](double xc) { return -std::expm1(-xc); });
        const SpectrumT z = perChannel(x, [](double xc) { return std::exp(-xc); });
        detail::addSample<RuleT, MediumT>(r, m, x, omz, z, double(K) * dt, tailLength, aov);
        r.terminated = maxChannel(r.T) < minTransmittance;
    }
    return r;
}

} // namespace zeta
