#pragma once
/// @file march_ray.h
/// @brief The tests' march of one ray through a density callable: integrateRay() over an
/// emission-absorption medium, without a kernel around it, and a span source over a list.

#include "integrate/ray_march.h"

#include <optional>
#include <utility>
#include <vector>

namespace zeta {

/// A span source over a fixed list (a stand-in for the sparse SpanWalker).
class ListSpans {
public:
    explicit ListSpans(std::vector<Span> spans) : mSpans(std::move(spans)) {}
    std::optional<Span> next()
    {
        if (mNext == mSpans.size()) return std::nullopt;
        return mSpans[mNext++];
    }

private:
    std::vector<Span> mSpans;
    std::size_t mNext = 0;
};

/// @brief A grey medium with a constant source: sigma_t = sigmaPerValue * density(p).
template <typename DensityF>
struct ConstantSourceMedium : SourceTerms<false, true, false> {
    using Spectrum = double;
    DensityF density;
    const EmissionAbsorption& m;

    MediumSample<double> operator()(const openvdb::Vec3d& p)
    {
        return MediumSample<double>{m.sigmaPerValue * density(p), openvdb::Vec3d(0.0), m.Le};
    }
    MediumSample<double> background() const
    {
        return MediumSample<double>{m.sigmaPerValue * m.backgroundValue, openvdb::Vec3d(0.0), m.Le};
    }
};

/// @brief integrateRay for the emission-absorption medium @a m over a density callable
/// (index position -> density).
template <typename RuleT, typename ZetaT, typename SpansT, typename DensityF>
RayResult
marchRay(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta, const EmissionAbsorption& m)
{
    ConstantSourceMedium<DensityF&> medium{{}, density, m};
    return integrateRay<RuleT>(ray, spans, medium, zeta, m.minTransmittance);
}

} // namespace zeta
