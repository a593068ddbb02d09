#pragma once
/// @file path_tracer.h
/// @brief One path of Monte Carlo volumetric path tracing through the scene's medium,
/// specialized at compile time for the effects the scene has.
///
/// A path leaves the camera, flies to a real collision by delta tracking against the
/// majorants (delta_tracking.h), scatters there by the Henyey-Greenstein phase function and
/// flies on, until it escapes to the background (a uniform environment light), runs out of
/// bounces or loses the roulette. What its flights pass is scored at their tentative
/// collisions by the collision estimator (f / rate, whose sum is the integral of T f along the
/// flight in expectation): emission and the constant terms at every one, so they are found
/// where nothing absorbs too, and the lights by next-event estimation (ratio-tracked shadow
/// rays) at a share of them (score()). Why no MIS: the lights are delta lights, which only next-event estimation
/// reaches, and the environment is uniform, for which phase sampling is the product's own
/// distribution; there is no second strategy for the same light to weigh.

#include "core/ray_box.h"
#include "integrate/delta_tracking.h"
#include "integrate/phase.h"
#include "integrate/spectrum.h"
#include "render/kernel_context.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <vector>

namespace zeta {

/// What one path brought back to the camera, split as the AOVs split it.
struct PathRadiance {
    openvdb::Vec3d background{0.0};  ///< the background seen through the primary ray
    openvdb::Vec3d emission{0.0};    ///< emission grids and the constant source, any bounce
    openvdb::Vec3d scatter{0.0};     ///< lights, ambient and the environment, after a scattering
    bool primaryCollided = false;    ///< the primary flight ended in a real collision
    openvdb::Vec3d L() const { return background + emission + scatter; }
};

/// What a path tracer's paths did, summed over a thread's paths.
struct PathCounts {
    std::uint64_t samples = 0;        ///< density evaluations of free flights
    std::uint64_t shadowSamples = 0;  ///< of shadow rays
    std::uint64_t scatterings = 0;    ///< real collisions a path scattered at
    std::uint64_t violations = 0;     ///< samples whose extinction exceeded their majorant (a bug)
};

/// @brief The per-thread tracer of one kernel.
/// @tparam DensitySamplerT index point -> density, over this path's voxels
/// @tparam EmissionT NoEmission, FieldEmission or DensityEmission (scene_medium.h)
/// @tparam Scatter the medium scatters (sigma_s > 0): paths continue past real collisions
/// @tparam Lights next-event estimation toward the scene's lights
template <typename DensitySamplerT, typename EmissionT, bool Scatter, bool Lights>
class PathTracer {
public:
    /// Paths scatter this many times before the roulette may end them.
    static constexpr int kRouletteBounces = 3;
    /// How much more often than at its real collisions the camera's flight estimates the
    /// lights (score()).
    static constexpr double kPrimaryNextEventBoost = 4.0;

    PathTracer(const KernelContext& c, DensitySamplerT density, EmissionT emission, GridTint<Vec3Sampler> tint)
        : mC(&c), mDensity(std::move(density)), mEmission(std::move(emission)), mTint(std::move(tint)),
          mSigma(c.sigmaPerValue[0]), mSource(c.constant.source != openvdb::Vec3d(0.0)),
          mAmbient(c.constant.ambient != openvdb::Vec3d(0.0))
    {
        // After the last bounce a path still finds emission and the environment; else it stops.
        mGathersAfterLast = EmissionT::kEnabled || mSource || c.I0 != openvdb::Vec3d(0.0);
    }

    /// One path of pixel ray @a pr (which enters the box), its light into @a out and its
    /// lights' shares into @a perLight (one per light, added to; may be null).
    void trace(const detail::PixelRay& pr, PathRandom& rng, PathRadiance& out, openvdb::Vec3d* perLight)
    {
        const KernelContext& c = *mC;
        out = PathRadiance{};
        openvdb::Vec3d beta(1.0), pos = pr.lattice->entry, d = pr.lattice->dir, w = pr.world.dir;
        double tMax = pr.lattice->length;
        for (int bounces = 0;;) {
            // Light scattered at this flight's collisions has taken one bounce more.
            const bool inScatter = Scatter && bounces < c.path.maxBounces;
            const FreeFlight f = deltaTrack(c.majorants, pos, d, tMax, rng, [&](double t, double rate) {
                const openvdb::Vec3d p = pos + d * t;
                const double density = mDensity(p);
                ++mCounts.samples;
                const double sigmaT = mSigma * density;
                mCounts.violations += sigmaT > rate ? 1 : 0;
                if (EmissionT::kEnabled || mSource || (inScatter && sigmaT > 0.0)) {
                    score(p, w, density, sigmaT, rate, beta, inScatter, bounces == 0, rng, out, perLight);
                }
                return sigmaT;
            });
            if (!f.collided) {
                (bounces > 0 ? out.scatter : out.background) += beta * c.I0;
                return;
            }
            out.primaryCollided = out.primaryCollided || bounces == 0;
            if constexpr (!Scatter) {
                return;
            } else {
                if (!inScatter) return;
                const openvdb::Vec3d x = pos + d * f.t;
                beta *= c.albedo * mTint(x);
                if (!(maxChannel(beta) > 0.0)) return;
                ++mCounts.scatterings;
                if (++bounces == c.path.maxBounces && !mGathersAfterLast) return;
                if (bounces >= kRouletteBounces) {
                    // Unbiased: a path that survives with probability q carries beta / q.
                    const double q = std::min(1.0, maxChannel(beta));
                    if (rng.uniform() >= q) return;
                    beta /= q;
                }
                const double u1 = rng.uniform(), u2 = rng.uniform();
                w = sampleHenyeyGreenstein(c.anisotropy, w, u1, u2);
                d = c.worldToIndex * w;
                pos = x;
                double t0, t1;
                if (!clipToBox(pos, d, c.box, t0, t1)) {
                    out.scatter += beta * c.I0;
                    return;
                }
                tMax = t1;
            }
        }
    }

    const PathCounts& counts() const { return mCounts; }

private:
    /// @brief What the collision estimator scores at a tentative collision at @a p of a flight
    /// along world direction @a w: the emission and constant source, and, where the flight may
    /// still scatter (@a inScatter), the light scattered there (ambient, and the lights by
    /// next-event estimation), each times the throughput over the majorant's @a rate.
    /// @details Next-event estimation runs at a tentative collision with probability
    /// P = min(1, boost sigma_t / rate), its light weighted by 1 / P: unbiased for any boost.
    /// Boost 1 is the real collision's rate, analog; the camera's flight takes
    /// kPrimaryNextEventBoost. Why: a thin wisp in a cube with a dense voxel gets few real
    /// collisions, its light from one path in hundreds, and then its variance estimate is as
    /// unreliable as its pixel (smoke_lit.json, one bounce, 128 paths: 8% of pixels beyond 4 sigma of their
    /// own variance at boost 1, 0.04% of those of opacity >= 0.05 at boost 4). Later flights
    /// stay analog: there the extra shadow rays cost more than they save (the full-bounce image's
    /// RMSE^2 x time 3.4e-3 at boost 1 everywhere, 3.8e-3 at 4 on the camera's flight, 5.4e-3 at
    /// 4 on every flight; 160x120, 64 paths, against 1024).
    ZETA_HOT_INLINE void score(const openvdb::Vec3d& p, const openvdb::Vec3d& w, double density, double sigmaT,
                               double rate, const openvdb::Vec3d& beta, bool inScatter, bool primary, PathRandom& rng,
                               PathRadiance& out, openvdb::Vec3d* perLight)
    {
        const KernelContext& c = *mC;
        const openvdb::Vec3d tint = mTint(p);
        const openvdb::Vec3d weight = beta / rate;
        openvdb::Vec3d emitted = c.constant.source * sigmaT;
        if constexpr (EmissionT::kEnabled) emitted += mEmission(p, density) * tint;
        out.emission += emitted * weight;
        if (!inScatter || !(sigmaT > 0.0)) return;
        // The constant ambient term holds the albedo already (KernelContext::constant).
        if (mAmbient) out.scatter += c.constant.ambient * tint * (sigmaT * weight);
        if constexpr (Lights) {
            const double P = std::min(1.0, (primary ? kPrimaryNextEventBoost : 1.0) * sigmaT / rate);
            if (P >= 1.0 || rng.uniform() < P) nextEvent(p, w, c.albedo * tint * (sigmaT * weight / P), rng, out, perLight);
        }
    }

    /// Next-event estimation at index point @a x of a flight along world direction @a w, each
    /// light's radiance, phase and ratio-tracked transmittance times @a beta (the throughput
    /// and the collision estimator's sigma_s / rate).
    void nextEvent(const openvdb::Vec3d& x, const openvdb::Vec3d& w, const openvdb::Vec3d& beta, PathRandom& rng,
                   PathRadiance& out, openvdb::Vec3d* perLight)
    {
        const KernelContext& c = *mC;
        const auto sigmaAt = [&](const openvdb::Vec3d& o, const openvdb::Vec3d& dir) {
            return [&, o, dir](double t, double rate) {
                const double sigmaT = mSigma * mDensity(o + dir * t);
                ++mCounts.shadowSamples;
                mCounts.violations += sigmaT > rate ? 1 : 0;
                return sigmaT;
            };
        };
        for (std::size_t l = 0; l < c.lights.size(); ++l) {
            const IndexLight& light = c.lights[l];
            openvdb::Vec3d dir, arriving;
            double tMax;
            double t0, t1;
            if (light.directional) {
                dir = light.toLightIndex;
                arriving = light.radiance * henyeyGreenstein(c.anisotropy, light.toLightWorld.dot(w));
                tMax = clipToBox(x, dir, c.box, t0, t1) ? t1 : 0.0;
            } else {
                const openvdb::Vec3d v = light.positionIndex - x, world = c.indexToWorld * v;
                const double r = world.length();
                if (!(r > 0.0)) continue;
                dir = v / r;
                arriving = light.radiance * (henyeyGreenstein(c.anisotropy, world.dot(w) / r) / (r * r));
                tMax = clipToBox(x, dir, c.box, t0, t1) ? std::min(t1, r) : 0.0;
            }
            const double T = tMax > 0.0 ? ratioTrack(c.majorants, x, dir, tMax, rng, sigmaAt(x, dir)) : 1.0;
            if (!(T > 0.0)) continue;
            const openvdb::Vec3d L = beta * arriving * T;
            out.scatter += L;
            if (perLight) perLight[l] += L;
        }
    }

    const KernelContext* mC;
    DensitySamplerT mDensity;
    EmissionT mEmission;
    GridTint<Vec3Sampler> mTint;
    double mSigma;  ///< grey extinction per unit density
    bool mSource, mAmbient, mGathersAfterLast = true;
    PathCounts mCounts;
};

} // namespace zeta
