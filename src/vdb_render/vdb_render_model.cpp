#include "vdb_render/vdb_render_model.h"

#include "core/format.h"
#include "core/hot_inline.h"
#include "core/stopwatch.h"
#include "render/arena.h"
#include "render/pixel_loop.h"
#include "render/render_budget.h"
#include "vdb/lazy_voxel_cache.h"
#include "vdb/leaf_bricks.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/light_columns.h"
#include "vdb/samplers.h"
#include "zeta/error.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/RayIntersector.h>
#include <openvdb/tools/RayTracer.h>

#include <tbb/enumerable_thread_specific.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

namespace zeta {

namespace {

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

/// One thread's state: its own intersector copies, density bricks and shadow-cache reader,
/// span lists reused per ray.
struct Tracer {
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
    Ray primaryRay;  ///< the camera ray in index space, clipped to the bbox
    std::vector<Ray::TimeSpan> primarySpans, shadowSpans;
    RenderStats stats;
    std::uint64_t cachedVoxels = 0;  ///< shadow rays cast to fill the cache

    Tracer(const openvdb::CoordBBox& bbox, const Intersector* master, const LeafOccupancy* leaves,
           const LightColumns* lightColumns, const LeafBricks& bricks, LazyVoxelCache* shadowCache)
        : box(bbox), occupancy(leaves), columns(lightColumns), density(bricks)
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

    /// @brief Call @a f(t, d) for every shadow sample of vdb_render's shadow ray from index point
    /// @a p whose density d reaches the cutoff, at distance t (voxels), until f returns false.
    /// @return false when the shadow ray misses the intersector's bbox.
    template <typename SampleF>
    bool forEachShadowSample(const Medium& m, const Vec3d& p, SampleF&& f)
    {
        Ray ray = m.shadowRay;
        ray.setEye(p);
        // What the intersector's setIndexRay does.
        if (!ray.clip(box)) return false;
        // The shadow lattice is measured from the sample, like the primary one from the eye,
        // so the first shadowStep voxels toward the light never attenuate.
        const double ss = m.shadowStep;
        if (occupancy) {
            // Why no spans: a lattice time lies in one of the intersector's spans exactly when
            // its point lies in a set block (to rounding of the span ends), and the bit test
            // per sample costs less than the DDA's step per block the spans would need.
            // Past its column's last block the shadow ray meets none (LightColumns).
            const double tEnd = columns ? columns->exitTime(p) : ray.t1();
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
        // The gain hack: optical depth shrinks with distance, to fake multiple scattering.
        auto addDepth = [&](double t, double d) { return d * m.shadowStep / (1.0 + t * m.gain); };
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

    /// March primaryRay through primarySpans, accumulating luminance and transmittance.
    void marchPrimary(const Medium& m, Vec3d& trans, Vec3d& lumi)
    {
        const Vec3d one(1.0);
        for (const Ray::TimeSpan& span : primarySpans) {
            // Lattice from the eye, restarted in every span, inclusive of t1.
            for (double t = m.step * std::ceil(span.t0 / m.step); t <= span.t1; t += m.step) {
                const Vec3d p = primaryRay(t);
                const double d = sample(p);
                ++stats.samples;
                // vdb_render drops thin samples outright: fog thinner than cutoff is empty.
                if (d < m.cutoff) continue;
                // A full step whatever the span: no partial first or last step.
                const Vec3d dT = expPerChannel(m, [&](double e) { return e * d * m.step; });
                Vec3d shadowTrans;
                double depth;
                // vdb_render drops the whole sample, luminance and transmittance, when the
                // shadow ray misses the bbox (a sample on the face the light leaves through).
                const bool lit = cache ? cachedShadowTransmittance(m, p, shadowTrans)
                                       : shadowTransmittance(m, p, shadowTrans, depth);
                if (!lit) continue;
                lumi += m.albedo * shadowTrans * trans * (one - dT);
                trans *= dT;
                // The squared RGB norm, not a channel, against cutoff: T is kept, alpha < 1.
                if (trans.lengthSqr() < m.cutoff) {
                    ++stats.terminated;
                    return;
                }
            }
        }
    }

    /// Render one pixel from its world camera ray into @a px (RGBA, left 0 on a miss).
    void tracePixel(const Medium& m, const Ray& worldRay, const openvdb::FloatGrid& grid, float* px)
    {
        ++stats.rays;
        // The camera ray goes to index space once; all times below are index times.
        // What the intersector's setIndexRay does (the clip), then its hits.
        primaryRay = worldRay.worldToIndex(grid);
        if (!primaryRay.clip(box)) return;
        ++stats.raysHit;
        if (occupancy) {
            occupancy->hits(primaryRay, primarySpans);
        } else {
            primary->setIndexRay(primaryRay);
            primary->hits(primarySpans);
        }
        stats.spans += primarySpans.size();
        Vec3d trans(1.0), lumi(0.0);
        marchPrimary(m, trans, lumi);
        px[0] = float(lumi[0]);
        px[1] = float(lumi[1]);
        px[2] = float(lumi[2]);
        px[3] = float(1.0f - trans.sum() / 3.0f);
    }
};

Medium
mediumOf(const VdbRenderSettings& s, const openvdb::FloatGrid& grid)
{
    const Vec3d extinction = -s.scatter - s.absorb;
    return Medium{extinction,
                  extinction[0] == extinction[1] && extinction[1] == extinction[2],
                  s.lightColor * s.scatter / (s.scatter + s.absorb),
                  s.gain,
                  s.cutoff,
                  s.step,
                  s.shadowStep,
                  s.shadowCacheSpacing,
                  std::log(s.cutoff / 3.0) / (2.0 * extinction[0]),
                  Ray(Vec3d(0.0), s.lightDir.unit()).worldToIndex(grid)};
}

/// Whether BaseCamera::lookAt can aim from @a eye at @a target: it swallows what math::aim
/// and AffineMap throw for a degenerate aim and silently keeps the unaimed camera.
bool
canAim(const Vec3d& eye, const Vec3d& target, const Vec3d& up)
{
    try {
        openvdb::Mat4d xform = openvdb::math::aim<openvdb::Mat4d>(eye - target, up);
        xform.postTranslate(eye);
        const openvdb::math::AffineMap map(xform);
        return true;
    } catch (const openvdb::ArithmeticError&) {
        return false;
    }
}

/// vdb_render's camera: OpenVDB's own, configured as vdb_render's main.cc does.
std::unique_ptr<openvdb::tools::BaseCamera>
makeCamera(openvdb::tools::Film& film, const openvdb::FloatGrid& grid, const VdbRenderSettings& s)
{
    using openvdb::tools::PerspectiveCamera;
    // vdb_render keeps these lengths (and -fov) in float, so they are rounded the same way.
    const float aperture = float(s.aperture);
    const float focal = s.fov ? float(PerspectiveCamera::fieldOfViewToFocalLength(float(*s.fov), aperture))
                              : float(s.focal);
    const float frame = float(s.frame), nearPlane = float(s.nearPlane), farPlane = float(s.farPlane);
    const Vec3d rotate = s.rotate.value_or(Vec3d(0.0));
    std::unique_ptr<openvdb::tools::BaseCamera> camera;
    if (s.camera == VdbRenderCamera::Perspective) {
        camera = std::make_unique<PerspectiveCamera>(film, rotate, s.translate, focal, aperture, nearPlane, farPlane);
    } else {
        camera = std::make_unique<openvdb::tools::OrthographicCamera>(film, rotate, s.translate, frame, nearPlane,
                                                                      farPlane);
    }
    // Neither rotate nor lookat: vdb_render aims at the centre of the active-voxel index bbox.
    const Vec3d target =
        s.lookat ? *s.lookat : grid.indexToWorld(grid.evalActiveVoxelBoundingBox().getCenter());
    if (s.lookat || !s.rotate) {
        if (!canAim(s.translate, target, s.up)) {
            throw InputError("--lookat " + str(target) + ": the camera at --translate " + str(s.translate) +
                             " cannot aim there with --up " + str(s.up) +
                             " (vdb_render would silently ignore the aim)");
        }
        camera->lookAt(target, s.up);
    }
    return camera;
}


/// renderVdbRenderModel(), inside the task arena of the settings' thread count.
Image
renderInArena(const openvdb::FloatGrid& grid, const VdbRenderSettings& s, const RenderControl& control,
              RenderStats* stats, int threads)
{
    Image image = s.crop ? Image(s.width, s.height, *s.crop) : Image(s.width, s.height);
    RenderStats total;
    total.threads = threads;
    // VolumeRayIntersector refuses an empty tree (so does vdb_render); nothing shows. Why the
    // test for an active value too: a tree of nodes without one leaves the intersector's bbox
    // inverted (INT_MAX..INT_MIN), and its DDA then steps past the int range. (The iterator
    // stops at the first active value, on this thread.)
    if (grid.empty() || !grid.tree().cbeginValueOn()) {
        total.rays = image.rgba.size() / 4;
        if (stats) *stats = total;
        return image;
    }

    const auto t0 = Clock::now();
    // BaseCamera needs a Film for the image size; it only reads its width and height here.
    openvdb::tools::Film film(std::size_t(s.width), std::size_t(s.height));
    const std::unique_ptr<openvdb::tools::BaseCamera> camera = makeCamera(film, grid, s);
    const openvdb::CoordBBox bbox = intersectorBox(grid.tree());
    const Medium medium = mediumOf(s, grid);
    const LeafBricks bricks(grid.tree());
    // The shadow cache covers every lattice node a primary sample's cell can read: those of
    // the blocks of the spans' leaves and tiles (the grid's topology), one node wider.
    std::unique_ptr<LazyVoxelCache> shadowCache;
    if (s.shadowCache) {
        openvdb::BoolTree nodes(false);
        const int shift = std::countr_zero(unsigned(s.shadowCacheSpacing));
        openvdb::BoolTree topology(grid.tree(), false, openvdb::TopologyCopy());
        topology.voxelizeActiveTiles();
        for (auto leaf = topology.cbeginLeaf(); leaf; ++leaf) {
            const openvdb::Coord o = leaf->origin(), e = o.offsetBy(openvdb::FloatTree::LeafNodeType::DIM - 1);
            nodes.fill(openvdb::CoordBBox(openvdb::Coord(o.x() >> shift, o.y() >> shift, o.z() >> shift),
                                          openvdb::Coord(e.x() >> shift, e.y() >> shift, e.z() >> shift)),
                       true, true);
        }
        openvdb::tools::dilateActiveValues(nodes, 1, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
        nodes.voxelizeActiveTiles();
        shadowCache = std::make_unique<LazyVoxelCache>(nodes);
    }
    const LeafOccupancy leaves(grid.tree(), bbox);
    const LeafOccupancy* occupancy = leaves.valid() ? &leaves : nullptr;
    std::optional<LightColumns> lightColumns;
    if (occupancy) lightColumns.emplace(grid.tree(), medium.shadowRay.dir());
    const LightColumns* columns = lightColumns && lightColumns->valid() ? &*lightColumns : nullptr;
    // Why only without the bitmap: the intersector copies the grid's whole topology.
    std::optional<Intersector> master;
    if (!occupancy) master.emplace(grid);
    tbb::enumerable_thread_specific<Tracer> tracers([&] {
        return Tracer(bbox, master ? &*master : nullptr, occupancy, columns, bricks, shadowCache.get());
    });
    total.setupSeconds = secondsSince(t0);

    const auto t1 = Clock::now();
    control.check();
    // A cancelled render skips its remaining rows, then throws below.
    forEachPixelRow(image.window, control, [&](int x0, int j, int x1, RenderStats&) {
        Tracer& tracer = tracers.local();
        for (int i = x0; i < x1; ++i) {
            tracer.tracePixel(medium, camera->getRay(std::size_t(i), std::size_t(j)), grid, image.pixel(i, j));
        }
    });
    control.check();
    total.seconds = secondsSince(t1);
    for (const Tracer& tracer : tracers) total += tracer.stats;
    // Side data: the leaf bitmap and light columns stand in for the span mask.
    total.maskBytes = leaves.memoryBytes() + (columns ? columns->memoryBytes() : 0);
    total.brickBytes = bricks.memoryBytes();
    total.bricksFilled = bricks.filledCount();
    total.bricksIndexed = bricks.brickCount();
    if (stats) *stats = total;
    return image;
}

} // namespace

Image
renderVdbRenderModel(const openvdb::FloatGrid& grid, const VdbRenderSettings& s, RenderStats* stats,
                     const RenderControl& control)
{
    validate(s);
    const openvdb::math::MapBase& map = *grid.transform().baseMap();
    if (!map.isLinear() || !grid.hasUniformVoxels()) {
        throw InputError("grid '" + grid.getName() + "': vdb_render's model needs a linear transform with uniform voxels");
    }
    return runInArena(s.threads, [&](int threads) { return renderInArena(grid, s, control, stats, threads); });
}

} // namespace zeta
