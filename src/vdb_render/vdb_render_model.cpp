#include "vdb_render/vdb_render_model.h"

#include "core/stopwatch.h"
#include "render/arena.h"
#include "render/pixel_loop.h"
#include "render/render_budget.h"
#include "simd/simd_level.h"
#include "vdb/lazy_voxel_cache.h"
#include "vdb/leaf_bricks.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/light_columns.h"
#include "vdb_render/vdb_render_camera.h"
#include "vdb_render/vdb_render_tracer.h"
#include "zeta/error.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"

#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/RayTracer.h>

#include <tbb/enumerable_thread_specific.h>

#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace zeta {

namespace {

using openvdb::Vec3d;
using vdb_render_model::Intersector;
using vdb_render_model::Ray;
using vdb_render_model::Medium;
using vdb_render_model::Tracer;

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

/// renderVdbRenderModel(), inside the task arena of the settings' thread count; @a simdMode is
/// s.simd resolved.
Image
renderInArena(const openvdb::FloatGrid& grid, const VdbRenderSettings& s, SimdMode simdMode,
              const RenderControl& control, RenderStats* stats, int threads)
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
    const std::unique_ptr<openvdb::tools::BaseCamera> camera = makeVdbRenderCamera(film, grid, s);
    image.camera = exrCameraOf(*camera, s.width, s.height, s.camera == VdbRenderCamera::Orthographic);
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
    // Shadow rays in packets: grey extinction (a depth per ray), exact shadows over the bitmap,
    // and a brick table the lanes read.
    const BrickTable table = bricks.table();
    const SimdMode simd = table.entries ? simdMode : SimdMode::Off;
    const MarchShadowRays march = medium.grey && !shadowCache && occupancy ? marchShadowRaysFor(simd) : nullptr;
    const SampleBoxPoints boxSamples = sampleBoxPointsFor(simd);
    const Vec3d lightDir = medium.shadowRay.dir();
    const ShadowLight light{table, {lightDir[0], lightDir[1], lightDir[2]}, medium.shadowStep, medium.gain,
                            medium.cutoff, medium.opaqueShadowDepth};
    tbb::enumerable_thread_specific<Tracer> tracers([&] {
        return Tracer(bbox, master ? &*master : nullptr, occupancy, columns, bricks, shadowCache.get(), march, boxSamples,
                      light);
    });
    total.setupSeconds = secondsSince(t0);

    const auto t1 = Clock::now();
    control.check();
    // A cancelled render skips its remaining rows, then throws below.
    const openvdb::math::MapBase& indexToWorld = *grid.transform().baseMap();
    forEachPixelRow(image.window, control, [&](int x0, int j, int x1, RenderStats&) {
        Tracer& tracer = tracers.local();
        for (int i = x0; i < x1; ++i) {
            tracer.tracePixel(medium, camera->getRay(std::size_t(i), std::size_t(j)), indexToWorld, image.pixel(i, j));
        }
        tracer.flush(medium);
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
    const SimdMode simd = resolveSimd(s.simd);
    const openvdb::math::MapBase& map = *grid.transform().baseMap();
    if (!map.isLinear() || !grid.hasUniformVoxels()) {
        throw InputError("grid '" + grid.getName() + "': vdb_render's model needs a linear transform with uniform voxels");
    }
    return runInArena(s.threads, [&](int threads) { return renderInArena(grid, s, simd, control, stats, threads); });
}

} // namespace zeta
