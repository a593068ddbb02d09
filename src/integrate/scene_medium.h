#pragma once
/// @file scene_medium.h
/// @brief The medium of a scene as the march reads it, specialized at compile time for the
/// effects the scene has: extinction (linear in density, or a transfer function), emission
/// (from a field, or none), lights with shadows (or none) and a constant term (or none).
///
/// Each effect is a small type with the same shape; SceneMedium composes them, and the
/// march (ray_march.h) forms only the MediumSample terms they declare. A scene without
/// lights has no light code in its kernel, casts no shadow ray, and so on.

#include "core/hot_inline.h"
#include "integrate/motion.h"
#include "integrate/phase.h"
#include "integrate/ray_march.h"
#include "integrate/value_table.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace zeta {

/// @brief sigma_t = sigmaPerValue * density, per channel (double: grey; Vec3d: RGB).
template <typename SpectrumT>
struct LinearExtinction {
    using Spectrum = SpectrumT;
    SpectrumT sigmaPerValue;
    SpectrumT operator()(double density) const { return sigmaPerValue * density; }
};

/// @brief sigma_t from a transfer function of the density (grey).
struct TabulatedExtinction {
    using Spectrum = double;
    const ValueTable<double>* sigma;
    double operator()(double density) const { return (*sigma)(density); }
};

/// @brief No emission term.
struct NoEmission {
    static constexpr bool kEnabled = false;
    openvdb::Vec3d operator()(const openvdb::Vec3d& /*p*/, double /*density*/) { return openvdb::Vec3d(0.0); }
};

/// @brief j = table(field(p)): an emission or temperature grid through its tabulated mapping.
template <typename FieldSamplerT>
struct FieldEmission {
    static constexpr bool kEnabled = true;
    FieldSamplerT field;
    const ValueTable<openvdb::Vec3d>* j;
    openvdb::Vec3d operator()(const openvdb::Vec3d& p, double /*density*/) { return (*j)(field(p)); }
};

/// @brief j = table(density): a transfer function's source, L(density) * sigma_t(density).
struct DensityEmission {
    static constexpr bool kEnabled = true;
    const ValueTable<openvdb::Vec3d>* j;
    openvdb::Vec3d operator()(const openvdb::Vec3d& /*p*/, double density) { return (*j)(density); }
};

/// @brief A light as the march uses it, in the density grid's index space.
struct IndexLight {
    bool directional = true;
    openvdb::Vec3d toLightWorld;  ///< directional: unit world vector toward the light
    openvdb::Vec3d toLightIndex;  ///< directional: its index image (index units per world unit)
    openvdb::Vec3d positionIndex; ///< point: index position
    openvdb::Vec3d radiance;      ///< color * intensity (point: at unit distance)
    int cache = -1;               ///< index of its shadow lookup (cache or map), or -1: march
};

/// @brief No lights: no in-scattering and no shadow rays.
struct NoLights {
    static constexpr bool kEnabled = false;
    void beginRay(const openvdb::Vec3d& /*worldDir*/) {}
    void setMotion(const Motion& /*motion*/) {}
    void setTime(double /*seconds*/) {}
    openvdb::Vec3d operator()(const openvdb::Vec3d& /*p*/, const openvdb::Vec3d& /*tint*/)
    {
        return openvdb::Vec3d(0.0);
    }
    const openvdb::Vec3d* perLight() const { return nullptr; }
    std::uint64_t shadowSamples() const { return 0; }
};

/// @brief Single scattering from every light, with its transmittance from a shadow march or,
/// for directional lights in cache or map mode, from a lookup.
/// @tparam MarcherT ShadowMarcher over this path's sampler and spans
/// @tparam CacheSamplerT D toward a tabulated light at an index position, with samples() (the
///         density samples it took), e.g. CachedShadowDepth or MappedShadowDepth
/// @details The in-scattered radiance per unit extinction at p is
///     Lscatter = albedo * sum_l phase(l . d) * L_l * exp(-sigmaPerValue * D_l(p))
/// with D_l the density integral toward light l (shadow_march.h).
template <typename SpectrumT, typename MarcherT, typename CacheSamplerT>
class SingleScattering {
public:
    static constexpr bool kEnabled = true;

    SingleScattering(const std::vector<IndexLight>& lights, const openvdb::Vec3d& albedo, const SpectrumT& sigmaPerValue,
                     double anisotropy, const openvdb::math::MapBase& map, MarcherT marcher,
                     std::vector<CacheSamplerT> caches)
        : mLights(&lights), mAlbedo(albedo), mSigma(sigmaPerValue), mG(anisotropy), mMarcher(std::move(marcher)),
          mCaches(std::move(caches)), mPerLight(lights.size()), mPhased(lights.size())
    {
        for (int a = 0; a < 3; ++a) {
            openvdb::Vec3d e(0.0);
            e[a] = 1.0;
            mJacobian[a] = map.applyJacobian(e);  // world image of index axis a
        }
    }

    /// The camera ray's unit world direction: directional lights' phase is fixed per ray.
    void beginRay(const openvdb::Vec3d& worldDir)
    {
        mDir = worldDir;
        for (std::size_t l = 0; l < mLights->size(); ++l) {
            const IndexLight& light = (*mLights)[l];
            if (light.directional) mPhased[l] = light.radiance * henyeyGreenstein(mG, light.toLightWorld.dot(worldDir));
        }
    }

    /// Shadow rays see the medium move as the camera ray does: at its time.
    void setMotion(const Motion& motion) { mMarcher.setMotion(motion); }
    void setTime(double seconds) { mMarcher.setTime(seconds); }

    /// Lscatter at index point p (per unit extinction), the albedo scaled by @a tint.
    openvdb::Vec3d operator()(const openvdb::Vec3d& p, const openvdb::Vec3d& tint)
    {
        openvdb::Vec3d sum(0.0);
        for (std::size_t l = 0; l < mLights->size(); ++l) {
            const IndexLight& light = (*mLights)[l];
            double D;
            openvdb::Vec3d arriving;
            if (light.directional) {
                D = light.cache >= 0 ? mCaches[light.cache](p)
                                     : mMarcher.depth(p, light.toLightIndex, kToInfinity, mShadowSamples);
                arriving = mPhased[l];
            } else {
                // Toward a point light: the world vector gives the distance and the phase.
                const openvdb::Vec3d v = light.positionIndex - p;
                const openvdb::Vec3d w = mJacobian[0] * v[0] + mJacobian[1] * v[1] + mJacobian[2] * v[2];
                const double r = w.length();
                if (!(r > 0.0)) {
                    mPerLight[l] = openvdb::Vec3d(0.0);
                    continue;
                }
                D = mMarcher.depth(p, v / r, r, mShadowSamples);
                arriving = light.radiance * (henyeyGreenstein(mG, w.dot(mDir) / r) / (r * r));
            }
            const openvdb::Vec3d L = mAlbedo * tint * arriving * toRgb(transmittance(D));
            mPerLight[l] = L;
            sum += L;
        }
        return sum;
    }

    const openvdb::Vec3d* perLight() const { return mPerLight.data(); }
    std::uint64_t shadowSamples() const
    {
        std::uint64_t n = mShadowSamples;
        for (const CacheSamplerT& cache : mCaches) n += cache.samples();
        return n;
    }

private:
    static constexpr double kToInfinity = std::numeric_limits<double>::infinity();

    SpectrumT transmittance(double D) const
    {
        return perChannel(mSigma, [D](double s) { return std::exp(-s * D); });
    }

    const std::vector<IndexLight>* mLights;
    openvdb::Vec3d mAlbedo;
    SpectrumT mSigma;
    double mG;
    MarcherT mMarcher;
    std::vector<CacheSamplerT> mCaches;
    std::vector<openvdb::Vec3d> mPerLight, mPhased;
    openvdb::Vec3d mJacobian[3];
    openvdb::Vec3d mDir{0.0, 0.0, 1.0};
    std::uint64_t mShadowSamples = 0;
};

/// @brief No colour grid.
struct NoTint {
    static constexpr bool kEnabled = false;
    openvdb::Vec3d operator()(const openvdb::Vec3d& /*p*/) { return openvdb::Vec3d(1.0); }
};

/// @brief A colour grid multiplying the albedo (in-scattered light and ambient) and emission;
/// white where the scene has none.
/// @details Why white at run time: the lit kernels take this tint with or without a grid
/// (beside a sample's shadow rays the test costs nothing, and a template argument doubled
/// the lit kernels to compile); white multiplies by exactly 1, so the image is NoTint's.
template <typename ColorSamplerT>
struct GridTint {
    static constexpr bool kEnabled = true;
    std::optional<ColorSamplerT> color;
    openvdb::Vec3d background{1.0};  ///< the colour between the grid's nodes
    openvdb::Vec3d operator()(const openvdb::Vec3d& p) { return color ? (*color)(p) : openvdb::Vec3d(1.0); }
};

/// @brief The constant terms: a source radiance (emission) and ambient * albedo (scatter).
struct ConstantTerms {
    openvdb::Vec3d source{0.0}, ambient{0.0};
};

/// @brief The medium of one scene and path, per thread.
/// @tparam ExtinctionT LinearExtinction<Spectrum> or TabulatedExtinction
/// @tparam EmissionT   NoEmission, FieldEmission or DensityEmission
/// @tparam LightsT     NoLights or SingleScattering
/// @tparam Constant    whether the constant source / ambient terms are present
/// @tparam TintT       NoTint or GridTint
template <typename DensitySamplerT, typename ExtinctionT, typename EmissionT, typename LightsT, bool Constant,
          typename TintT = NoTint>
class SceneMedium : public SourceTerms<LightsT::kEnabled || Constant, Constant, EmissionT::kEnabled> {
public:
    using Spectrum = typename ExtinctionT::Spectrum;

    /// @param backgroundDensity, backgroundEmission what the grids hold between their nodes
    SceneMedium(DensitySamplerT density, ExtinctionT extinction, EmissionT emission, LightsT lights,
                ConstantTerms constant, double backgroundDensity, const openvdb::Vec3d& backgroundEmission,
                TintT tint = TintT{})
        : mDensity(std::move(density)), mExtinction(extinction), mEmission(std::move(emission)),
          mLights(std::move(lights)), mConstant(constant), mBackgroundDensity(backgroundDensity),
          mBackgroundEmission(backgroundEmission), mTint(std::move(tint))
    {
    }

    void beginRay(const openvdb::Vec3d& worldDir) { mLights.beginRay(worldDir); }
    /// Moving media: the velocity, and the time of each ray (seconds from the frame).
    void setMotion(const Motion& motion)
    {
        mMotion = motion;
        mLights.setMotion(motion);
    }
    void setTime(double seconds)
    {
        mMotion.setTime(seconds);
        mLights.setTime(seconds);
    }

    /// The medium at index point @a p: its grids read where it was at the frame (motion.h),
    /// its shadow rays cast from @a p.
    ZETA_HOT_INLINE MediumSample<Spectrum> operator()(const openvdb::Vec3d& p)
    {
        const openvdb::Vec3d q = mMotion.source(p);
        const double density = mDensity(q);
        MediumSample<Spectrum> m;
        m.sigmaT = mExtinction(density);
        // The medium's colour scales its albedo (light and ambient scattered) and its emission.
        openvdb::Vec3d tint(1.0);
        if constexpr (TintT::kEnabled) tint = mTint(q);
        if constexpr (Constant) {
            m.Lsource = mConstant.source;
            m.Lscatter = mConstant.ambient;
            if constexpr (TintT::kEnabled) m.Lscatter *= tint;
        }
        if constexpr (EmissionT::kEnabled) {
            m.j = mEmission(q, density);
            if constexpr (TintT::kEnabled) m.j *= tint;
        }
        if constexpr (LightsT::kEnabled) {
            // Why only where there is extinction: in-scattering is weighted by 1 - zeta, so
            // an empty sample would cast its shadow rays for nothing.
            if (maxChannel(m.sigmaT) > 0.0) {
                m.Lscatter += mLights(p, tint);
                m.perLight = mLights.perLight();
            }
        }
        return m;
    }

    /// What the gaps between spans hold. Constant only without lights (the renderer walks
    /// whole rays when lights meet a non-zero background).
    MediumSample<Spectrum> background() const
    {
        MediumSample<Spectrum> m;
        m.sigmaT = mExtinction(mBackgroundDensity);
        if constexpr (Constant) {
            m.Lsource = mConstant.source;
            m.Lscatter = mConstant.ambient;
        }
        if constexpr (EmissionT::kEnabled) m.j = mBackgroundEmission;
        if constexpr (TintT::kEnabled) {
            m.Lscatter *= mTint.background;
            m.j *= mTint.background;
        }
        return m;
    }

    std::uint64_t shadowSamples() const { return mLights.shadowSamples(); }

private:
    DensitySamplerT mDensity;
    ExtinctionT mExtinction;
    EmissionT mEmission;
    LightsT mLights;
    ConstantTerms mConstant;
    double mBackgroundDensity;
    openvdb::Vec3d mBackgroundEmission;
    TintT mTint;
    Motion mMotion;
};

} // namespace zeta
