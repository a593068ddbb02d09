#pragma once
/// @file path_random.h
/// @brief The random numbers of one path: a stream that is a pure function of the seed, the
/// pixel and the sample's number, so an image is bit-identical at any thread count, crop or tile.

#include "core/hot_inline.h"

#include <cstdint>

namespace zeta {

/// @brief splitmix64 (Steele, Lea and Flood 2014) keyed by (seed, pixel, sample): the state
/// advances by the golden-ratio increment and each output is the state's finalized hash.
class PathRandom {
public:
    PathRandom(std::uint64_t seed, int i, int j, std::uint64_t sample)
    {
        constexpr std::uint64_t kPathSalt = 0x7061746874726163ull;  // "pathtrac": apart from the jitter's streams
        const std::uint64_t pixel = (std::uint64_t(std::uint32_t(j)) << 32) | std::uint32_t(i);
        mState = mix(mix(mix(seed ^ kPathSalt) ^ pixel) + sample);
    }

    /// Uniform in [0, 1), 53 bits.
    ZETA_HOT_INLINE double uniform() { return double(next() >> 11) * 0x1.0p-53; }

private:
    static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ull;
    ZETA_HOT_INLINE static std::uint64_t mix(std::uint64_t z)
    {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    ZETA_HOT_INLINE std::uint64_t next() { return mix(mState += kGolden); }

    std::uint64_t mState;
};

} // namespace zeta
