#pragma once
/// @file shadow_lookup.h
/// @brief A directional light's shadow as a lookup: its shadow cache or its shadow map.

#include "render/shadow_cache.h"
#include "render/shadow_map.h"

#include <optional>
#include <utility>

namespace zeta {

/// @brief D toward one directional light at an index point, from whichever table the render
/// built for it (--shadows cache or map); per thread.
/// @details Why one type for both: the single-scattering medium keeps one vector of lookups,
/// chosen light by light at run time (IndexLight::cache); a render builds one kind, so the
/// branch below always goes the same way.
/// @tparam MarcherT ShadowMarcher over the render's density sampler and spans
template <typename MarcherT>
class ShadowLookup {
public:
    explicit ShadowLookup(CachedShadowDepth<MarcherT> cache) : mCache(std::move(cache)) {}
    explicit ShadowLookup(MappedShadowDepth<MarcherT> map) : mMap(std::move(map)) {}

    /// D at index point @a p.
    double operator()(const openvdb::Vec3d& p) { return mMap ? (*mMap)(p) : (*mCache)(p); }
    /// Density samples its marches took.
    std::uint64_t samples() const { return mMap ? mMap->samples() : mCache->samples(); }

private:
    std::optional<CachedShadowDepth<MarcherT>> mCache;
    std::optional<MappedShadowDepth<MarcherT>> mMap;
};

} // namespace zeta
