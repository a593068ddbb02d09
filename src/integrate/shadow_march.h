#pragma once
/// @file shadow_march.h
/// @brief Optical depth from a point toward a light, over the same spans primary rays walk.

#include "core/hot_inline.h"
#include "core/ray_box.h"
#include "integrate/motion.h"
#include "integrate/ray_march.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <limits>

namespace zeta {

/// @brief The density integral D = integral of density ds along a shadow ray (world units),
/// by the midpoint rule on the ray's own lattice, skipping empty space like a primary ray.
/// @details Transmittance toward the light is then exp(-sigma_t_per_density * D) per channel,
/// so one march serves every channel. Like primary rays, the medium ends at the support box.
/// @tparam SamplerT density sampler (index position -> density), per thread
/// @tparam WalkerT  SpanWalker (sparse) or DenseSpans (every sample)
template <typename SamplerT, typename WalkerT>
class ShadowMarcher {
public:
    /// @param box     support box, index space
    /// @param dt      shadow step, world units
    /// @param stopDepth D beyond which the light is taken as fully blocked (inf: never)
    ShadowMarcher(SamplerT density, WalkerT walker, const openvdb::BBoxd& box, double dt, double background,
                  double stopDepth)
        : mDensity(std::move(density)), mWalker(std::move(walker)), mBox(box), mDt(dt), mBackground(background),
          mStopDepth(stopDepth)
    {
    }

    /// D from index point @a p along @a dir (index image of a unit world direction), for
    /// world distances t in (0, tMax]. Counts its samples into @a samples.
    double depth(const openvdb::Vec3d& p, const openvdb::Vec3d& dir, double tMax, std::uint64_t& samples)
    {
        double t0, t1;
        if (!clipToBox(p, dir, mBox, t0, t1)) return 0.0;
        t0 = std::max(t0, 0.0);
        t1 = std::min(t1, tMax);
        if (!(t1 > t0)) return 0.0;
        const RayLattice ray{p + dir * t0, dir, t1 - t0, mDt, kShadowOffset};
        double D = 0.0, gaps = 0.0;  // density integral in spans; lattice steps between them
        mWalker.start(ray.entry, ray.dir, ray.length);
        const LatticeEnd end = walkLattice(
            ray, mWalker, [](const Span&) { return false; },
            [&](std::int64_t, std::int64_t count) {
                gaps += double(count);
                return false;
            },
            [&](std::int64_t k0, std::int64_t k1) {
                for (std::int64_t k = k0; k < k1; ++k) D += mDensity(mMotion.source(ray.at(ray.sampleTime(k))));
                samples += std::uint64_t(k1 - k0);
                return (D + gaps * mBackground) * mDt > mStopDepth;
            });
        if (end.stopped) return std::numeric_limits<double>::infinity();
        const double tailLength = end.tailLength;
        double tail = mBackground;
        if (tailLength > 0.0 && end.tailInSpan) {
            tail = mDensity(mMotion.source(ray.at(end.tTail)));
            ++samples;
        }
        return (D + gaps * mBackground) * mDt + tail * tailLength;
    }

    /// The density at index point @a p, as this march samples it (at the frame: the shadow
    /// caches and maps, which use it, hold a static medium).
    ZETA_HOT_INLINE double density(const openvdb::Vec3d& p) { return mDensity(p); }
    /// A moving medium's velocity, and the time of the camera ray a shadow ray serves.
    void setMotion(const Motion& motion) { mMotion = motion; }
    void setTime(double seconds) { mMotion.setTime(seconds); }
    /// Where in each shadow step its sample sits: the midpoint.
    static constexpr double kShadowOffset = 0.5;

private:
    SamplerT mDensity;
    WalkerT mWalker;
    openvdb::BBoxd mBox;
    double mDt, mBackground, mStopDepth;
    Motion mMotion;
};

/// @brief A span source that yields each ray whole: the dense path's walker.
class DenseSpans {
public:
    void start(const openvdb::Vec3d& /*origin*/, const openvdb::Vec3d& /*dir*/, double tMax)
    {
        mRay.emplace(tMax);
    }
    std::optional<Span> next() { return mRay->next(); }

private:
    std::optional<WholeRay> mRay;
};

} // namespace zeta
