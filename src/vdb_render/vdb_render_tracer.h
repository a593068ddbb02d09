#pragma once
/// @file vdb_render_tracer.h
/// @brief One render thread of the vdb_render model (vdb_render_model.h): its primary march,
/// vdb_render's shadow rays one at a time or in SIMD packets, and the shadow cache's reader.
/// Included by vdb_render_model.cpp alone.

#include "core/convention.h"
#include "core/hot_inline.h"
#include "simd/box_samples.h"
#include "simd/shadow_rays.h"
#include "vdb/lazy_voxel_cache.h"
#include "vdb/leaf_bricks.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/light_columns.h"
#include "zeta/stats.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/RayIntersector.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace zeta::vdb_render_model {

using openvdb::Vec3d;
using Ray = openvdb::math::Ray<double>;
/// vdb_render's intersector: leaf / active-tile spans, dilation 0.
using Intersector = openvdb::tools::VolumeRayIntersector<openvdb::FloatGrid>;



/// The per-render constants of VolumeRender::render, in index space.
struct Medium {
    Vec3d extinction;  ///< −(σs + σa) per voxel: negated, as vdb_render feeds it straight to exp
    /// All channels of extinction equal: one exp serves them all, bit for bit.
    bool grey;
    Vec3d albedo;      ///< lightColor·σs/(σs + σa)
    double gain, cutoff, step, shadowStep;
    int cacheSpacing;  ///< shadow cache node spacing, voxels (a power of two)
    /// Grey extinction only: the shadow depth past which vdb_render stops a shadow ray, where
    /// 3 exp(2 extinction depth) < cutoff (infinite for cutoff 0).
    double opaqueShadowDepth;
    /// vdb_render's world shadow ray (eye 0, unit light direction, default times) mapped to
    /// index space once; the map is linear, so only the eye changes from sample to sample.
    Ray shadowRay;
};

/// exp(depth(e)) for each channel's extinction e; one exp when the channels are equal (the
/// same argument gives the same result, so the image does not change).
template <typename DepthF>
Vec3d
expPerChannel(const Medium& m, DepthF&& depth)
{
    if (m.grey) return Vec3d(std::exp(depth(m.extinction[0])));
    return Vec3d(std::exp(depth(m.extinction[0])), std::exp(depth(m.extinction[1])), std::exp(depth(m.extinction[2])));
}

/// The shadow cache's value where a voxel's shadow ray misses the bbox: NaN, so any cell
/// touching it falls back to the exact shadow ray.
constexpr float kShadowMiss = std::numeric_limits<float>::quiet_NaN();

/// A primary sample that scatters light: T before it, its opacity 1 - dT, and its shadow
/// transmittance (known at once, or once the packet march has summed its shadow ray).
struct LitSample {
    Vec3d trans, opacity, shadow;
};

/// A pixel whose luminance waits for its lit samples' shadows.
struct PendingPixel {
    float* px;
    std::size_t first, end;  ///< its samples in Tracer::lit
};

/// One thread's state: its own intersector copies, density bricks and shadow-cache reader,
/// span lists and sample buffers reused per ray.
struct Tracer {
    /// The lit samples a row gathers before their shadow rays are marched: enough to keep the
    /// lanes full, few enough to stay in the core's cache.
    static constexpr std::size_t kFlushSamples = 1024;

    /// The intersector's bbox (node granular, one past its leaves' and tiles' ends).
    openvdb::CoordBBox box;
    /// Copies of the intersector, where the bitmap cannot serve (else empty).
    std::optional<Intersector> primary, shadow;
    /// The leaf bitmap when it could be built: primary rays' spans and shadow samples' blocks
    /// (else the intersector's spans).
    const LeafOccupancy* occupancy;
    /// Where shadow rays leave the grid's last block, with the bitmap (else null).
    const LightColumns* columns;
    BrickVoxels density;
    std::optional<LazyVoxelCache::Reader> cache;
    /// The SIMD march of grey shadow rays over the bricks (else null: one ray at a time).
    MarchShadowRays march;
    /// The SIMD primary samples over the bricks (else null).
    SampleBoxPoints boxSamples;
    /// Primary samples sampled at once: two groups of lanes; a ray that stops wastes fewer.
    static constexpr int kChunk = 2 * kMaxBrickRunLanes;
    double times[kChunk], densities[kChunk];
    ShadowLight light;
    Ray primaryRay;  ///< the camera ray in index space, clipped to the bbox
    std::vector<Ray::TimeSpan> primarySpans, shadowSpans;
    std::vector<LitSample> lit;
    std::vector<ShadowRay> shadowRays;  ///< with march: lit[i]'s shadow ray
    std::vector<double> shadowDepths;
    std::vector<PendingPixel> pending;
    RenderStats stats;
    std::uint64_t cachedVoxels = 0;  ///< shadow rays cast to fill the cache

    Tracer(const openvdb::CoordBBox& bbox, const Intersector* master, const LeafOccupancy* leaves,
           const LightColumns* lightColumns, const LeafBricks& bricks, LazyVoxelCache* shadowCache,
           MarchShadowRays marchRays, SampleBoxPoints boxPoints, const ShadowLight& shadowLight)
        : box(bbox), occupancy(leaves), columns(lightColumns), density(bricks), march(marchRays),
          boxSamples(boxPoints), light(shadowLight)
    {
        if (master) {
            primary.emplace(*master);
            shadow.emplace(*master);
        }
        if (shadowCache) cache.emplace(*shadowCache);
    }

    /// Trilinear density at index point @a p, whose cell is @a ijk (floor of p): BoxSampler's
    /// arithmetic, in float, on a stencil read from the bricks, so the value is
    /// GridSampler::wsSample's bit for bit.
    ZETA_HOT_INLINE double sample(const openvdb::Coord& ijk, const Vec3d& p)
    {
        const Vec3d uvw = p - ijk.asVec3d();
        float v[8];
        density.stencil(ijk, v);
        float data[2][2][2] = {{{v[0], v[4]}, {v[2], v[6]}}, {{v[1], v[5]}, {v[3], v[7]}}};
        return openvdb::tools::BoxSampler::trilinearInterpolation(data, uvw);
    }

    /// local_util::floorVec3's int(std::floor(x)) per axis is trilinearCell's floorToInt.
    double sample(const Vec3d& p) { return sample(trilinearCell(p), p); }

    /// @brief vdb_render's shadow ray from index point @a p into @a ray, clipped to the bbox
    /// (what the intersector's setIndexRay does); false where it misses.
    bool shadowRayFrom(const Medium& m, const Vec3d& p, Ray& ray) const
    {
        ray = m.shadowRay;
        ray.setEye(p);
        return ray.clip(box);
    }

    /// The time past which the shadow ray from @a p meets no block: its column's last block's
    /// exit (LightColumns), else the bbox's (ray.t1()).
    double shadowRayEnd(const Vec3d& p, const Ray& ray) const { return columns ? columns->exitTime(p) : ray.t1(); }

    /// The gain hack: optical depth shrinks with distance @a t, to fake multiple scattering.
    static double shadowDepthTerm(const Medium& m, double t, double d) { return d * m.shadowStep / (1.0 + t * m.gain); }

    /// @brief Call @a f(t, d) for every shadow sample of vdb_render's shadow ray from index point
    /// @a p whose density d reaches the cutoff, at distance t (voxels), until f returns false.
    /// @return false when the shadow ray misses the intersector's bbox.
    template <typename SampleF>
    bool forEachShadowSample(const Medium& m, const Vec3d& p, SampleF&& f)
    {
        Ray ray;
        if (!shadowRayFrom(m, p, ray)) return false;
        // The shadow lattice is measured from the sample, like the primary one from the eye,
        // so the first shadowStep voxels toward the light never attenuate.
        const double ss = m.shadowStep;
        if (occupancy) {
            // Why no spans: a lattice time lies in one of the intersector's spans exactly when
            // its point lies in a set block (to rounding of the span ends), and the bit test
            // per sample costs less than the DDA's step per block the spans would need.
            const double tEnd = shadowRayEnd(p, ray);
            occupancy->forEachOccupiedLatticePoint(ray, ss, tEnd, [&](double k, const Vec3d& q, const openvdb::Coord& ijk) {
                const double d = sample(ijk, q);
                ++stats.shadowSamples;
                return d < m.cutoff || f(k * ss, d);
            });
            return true;
        }
        shadow->setIndexRay(ray);
        shadow->hits(shadowSpans);
        for (const Ray::TimeSpan& span : shadowSpans) {
            for (double t = ss * std::ceil(span.t0 / ss); t <= span.t1; t += ss) {
                const double d = sample(ray(t));
                ++stats.shadowSamples;
                if (d >= m.cutoff && !f(t, d)) return true;
            }
        }
        return true;
    }

    /// @brief Transmittance toward the light from index point @a p, and @a depth, the sum of
    /// the shadow samples' density * shadowStep / (1 + t * gain) (trans = exp(extinction * depth)).
    /// @return false when the shadow ray misses the intersector's bbox.
    bool shadowTransmittance(const Medium& m, const Vec3d& p, Vec3d& trans, double& depth)
    {
        depth = 0.0;
        auto addDepth = [&](double t, double d) { return shadowDepthTerm(m, t, d); };
        if (m.grey) {
            // Why no exp per sample: with equal channels vdb_render's product of exps is
            // exp(extinction * depth) to rounding, and its stop (|trans|^2 < cutoff) is a depth.
            // Why a local sum: through the reference it went to memory at every sample.
            double sum = 0.0;
            const bool hit = forEachShadowSample(m, p, [&](double t, double d) {
                sum += addDepth(t, d);
                return sum <= m.opaqueShadowDepth;
            });
            depth = sum;
            trans = Vec3d(std::exp(m.extinction[0] * sum));
            return hit;
        }
        trans = Vec3d(1.0);
        return forEachShadowSample(m, p, [&](double t, double d) {
            const double dDepth = addDepth(t, d);
            trans *= expPerChannel(m, [&](double e) { return e * dDepth; });
            depth += dDepth;
            return trans.lengthSqr() >= m.cutoff;
        });
    }

    /// @brief Transmittance toward the light from index point @a p through the shadow cache:
    /// the depth of shadowTransmittance at the eight voxels around p, blended trilinearly.
    /// @return false where vdb_render's shadow ray from p misses the bbox.
    bool cachedShadowTransmittance(const Medium& m, const Vec3d& p, Vec3d& trans)
    {
        // Lattice coordinates: node n sits at index point n * spacing.
        const double h = m.cacheSpacing;
        auto depthAt = [&](const openvdb::Coord& node) {
            Vec3d unused;
            double depth;
            return shadowTransmittance(m, node.asVec3d() * h, unused, depth) ? float(depth) : kShadowMiss;
        };
        const double depth = cache->blend(p / h, depthAt, cachedVoxels, stats.shadowSamples);
        if (!std::isfinite(depth)) {
            double exactDepth;
            return shadowTransmittance(m, p, trans, exactDepth);
        }
        trans = expPerChannel(m, [&](double e) { return e * depth; });
        return true;
    }

    /// @brief The shadow ray of the lit sample at @a p for the packet march, queued; false
    /// where it misses the bbox (what forEachShadowSample sets up, without its walk).
    bool queueShadowRay(const Medium& m, const Vec3d& p)
    {
        Ray ray;
        if (!shadowRayFrom(m, p, ray)) return false;
        shadowRays.push_back(
            ShadowRay{{p[0], p[1], p[2]}, std::ceil(ray.t0() / m.shadowStep), std::min(ray.t1(), shadowRayEnd(p, ray))});
        return true;
    }

    /// @brief Lane @a l's sample, which the packet march left to the scalar stencils (a
    /// brick to fill, a tile read through the tree): forEachShadowSample's step, on the lane.
    void sampleBlockedLane(const Medium& m, ShadowLanes& lanes, int l)
    {
        const double k = lanes.k[l], t = k * m.shadowStep;
        const Vec3d q = Vec3d(lanes.eye[0][l], lanes.eye[1][l], lanes.eye[2][l]) + m.shadowRay.dir() * t;
        const openvdb::Coord ijk = trilinearCell(q);
        if (occupancy->occupied(ijk)) {
            const double d = sample(ijk, q);
            ++stats.shadowSamples;
            if (!(d < m.cutoff)) {
                lanes.depth[l] += shadowDepthTerm(m, t, d);
                if (!(lanes.depth[l] <= m.opaqueShadowDepth)) lanes.t1[l] = -std::numeric_limits<double>::infinity();
            }
        }
        lanes.k[l] = k + 1.0;
    }

    /// The densities at primaryRay(times[i]), i < n, into densities: in SIMD where the table
    /// serves, else through the scalar stencils (which fill the bricks they reach).
    void samplePrimary(int n)
    {
        const Vec3d& eye = primaryRay.eye();
        const Vec3d& dir = primaryRay.dir();
        for (int i = 0; i < n;) {
            if (boxSamples) {
                i += boxSamples(BoxSamplePoints{light.table, {eye[0], eye[1], eye[2]}, {dir[0], dir[1], dir[2]},
                                                times + i, n - i},
                                densities + i);
            }
            for (const int end = boxSamples ? std::min(n, i + kMaxBrickRunLanes) : n; i < end; ++i) {
                densities[i] = sample(primaryRay(times[i]));
            }
        }
    }

    /// @brief The primary sample at @a p of density @a d into lit (transmittance @a trans).
    /// @return false once the ray stops.
    bool takePrimarySample(const Medium& m, const Vec3d& p, double d, Vec3d& trans)
    {
        ++stats.samples;
        // vdb_render drops thin samples outright: fog thinner than cutoff is empty.
        if (d < m.cutoff) return true;
        // A full step whatever the span: no partial first or last step.
        const Vec3d dT = expPerChannel(m, [&](double e) { return e * d * m.step; });
        LitSample s{trans, Vec3d(1.0) - dT, Vec3d(1.0)};
        double depth;
        // vdb_render drops the whole sample, luminance and transmittance, when the shadow ray
        // misses the bbox (a sample on the face the light leaves through).
        const bool isLit = march ? queueShadowRay(m, p)
                           : cache ? cachedShadowTransmittance(m, p, s.shadow)
                                   : shadowTransmittance(m, p, s.shadow, depth);
        if (!isLit) return true;
        lit.push_back(s);
        trans *= dT;
        // The squared RGB norm, not a channel, against cutoff: T is kept, alpha < 1.
        if (trans.lengthSqr() < m.cutoff) {
            ++stats.terminated;
            return false;
        }
        return true;
    }

    /// March primaryRay through primarySpans into lit (transmittance @a trans).
    void marchPrimary(const Medium& m, Vec3d& trans)
    {
        for (const Ray::TimeSpan& span : primarySpans) {
            // Lattice from the eye, restarted in every span, inclusive of t1; its times as
            // vdb_render steps them (t += step), kChunk at a time.
            double t = m.step * std::ceil(span.t0 / m.step);
            while (t <= span.t1) {
                int n = 0;
                for (; n < kChunk && t <= span.t1; ++n, t += m.step) times[n] = t;
                samplePrimary(n);
                for (int i = 0; i < n; ++i) {
                    if (!takePrimarySample(m, primaryRay(times[i]), densities[i], trans)) return;
                }
            }
        }
    }

    /// @brief The shadows of the queued samples (the packet march), then the pending pixels'
    /// luminance, each summed in its samples' order as vdb_render sums it.
    void flush(const Medium& m)
    {
        if (!shadowRays.empty()) {
            shadowDepths.resize(shadowRays.size());
            ShadowLanes lanes;
            startShadowLanes(lanes);
            for (;;) {
                march(light, shadowRays.data(), int(shadowRays.size()), shadowDepths.data(), lanes);
                if (lanes.blocked == 0) break;
                for (int l = 0; l < ShadowLanes::kLanes; ++l) {
                    if ((lanes.blocked >> l) & 1u) sampleBlockedLane(m, lanes, l);
                }
            }
            stats.shadowSamples += std::uint64_t(lanes.samples);
            // Grey: exp(extinction * depth), as shadowTransmittance forms it.
            for (std::size_t i = 0; i < shadowRays.size(); ++i) {
                lit[i].shadow = Vec3d(std::exp(m.extinction[0] * shadowDepths[i]));
            }
            shadowRays.clear();
        }
        for (const PendingPixel& pixel : pending) {
            Vec3d lumi(0.0);
            for (std::size_t i = pixel.first; i < pixel.end; ++i) {
                lumi += m.albedo * lit[i].shadow * lit[i].trans * lit[i].opacity;
            }
            pixel.px[0] = float(lumi[0]);
            pixel.px[1] = float(lumi[1]);
            pixel.px[2] = float(lumi[2]);
        }
        pending.clear();
        lit.clear();
    }

    /// @brief Render one pixel from its world camera ray into @a px (RGBA, left 0 on a miss):
    /// its alpha now, its colour at the next flush.
    /// @a indexToWorld is the grid's map: Ray::worldToIndex(grid) without the shared pointer
    /// that grid.transform().baseMap() copies (and releases) at every ray.
    void tracePixel(const Medium& m, const Ray& worldRay, const openvdb::math::MapBase& indexToWorld, float* px)
    {
        ++stats.rays;
        // The camera ray goes to index space once; all times below are index times.
        // What the intersector's setIndexRay does (the clip), then its hits.
        primaryRay = worldRay.applyInverseMap(indexToWorld);
        if (!primaryRay.clip(box)) return;
        ++stats.raysHit;
        if (occupancy) {
            occupancy->hits(primaryRay, primarySpans);
        } else {
            primary->setIndexRay(primaryRay);
            primary->hits(primarySpans);
        }
        stats.spans += primarySpans.size();
        Vec3d trans(1.0);
        const std::size_t first = lit.size();
        marchPrimary(m, trans);
        px[3] = float(1.0f - trans.sum() / 3.0f);
        pending.push_back(PendingPixel{px, first, lit.size()});
        if (lit.size() >= kFlushSamples) flush(m);
    }
};

} // namespace zeta::vdb_render_model
