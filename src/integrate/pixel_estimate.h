#pragma once
/// @file pixel_estimate.h
/// @brief A pixel's Monte Carlo estimate: the running mean and spread of its samples' RGB.

#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdint>

namespace zeta {

/// @brief Welford's running mean and sum of squared deviations, per channel, in double.
/// @details Why Welford: a sum of squares less the squared sum cancels catastrophically for a
/// bright pixel with little noise; the running form keeps the variance's digits.
struct PixelEstimate {
    std::uint64_t n = 0;
    openvdb::Vec3d mean{0.0}, m2{0.0};

    void add(const openvdb::Vec3d& x)
    {
        ++n;
        const openvdb::Vec3d delta = x - mean;
        mean += delta / double(n);
        for (int ch = 0; ch < 3; ++ch) m2[ch] += delta[ch] * (x[ch] - mean[ch]);
    }
    /// The variance of the mean (the squared standard error) per channel: s^2 / n, with s^2
    /// the unbiased sample variance; 0 below two samples.
    openvdb::Vec3d varianceOfMean() const
    {
        if (n < 2) return openvdb::Vec3d(0.0);
        return m2 / (double(n) * double(n - 1));
    }
    /// The largest channel's standard error of the mean.
    double standardError() const
    {
        const openvdb::Vec3d v = varianceOfMean();
        return std::sqrt(std::max(v[0], std::max(v[1], v[2])));
    }
};

} // namespace zeta
