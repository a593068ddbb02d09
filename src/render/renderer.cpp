#include "render/renderer.h"

#include "core/error.h"
#include "core/ray_box.h"
#include "integrate/optical_table.h"
#include "integrate/cell_march.h"
#include "integrate/linear_march.h"
#include "integrate/ray_march.h"
#include "vdb/dense_grid.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "vdb/span_walker.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>

namespace zeta {

namespace {

/// Image tiles are the unit of parallel work and of progress.
constexpr int kTileSize = 16;
/// Largest image side zeta accepts, in pixels.
constexpr int kMaxImageSide = 1 << 16;
/// Largest 1 - zeta table, in intervals.
constexpr int kMaxTableSize = 1 << 24;
/// Most worker threads a render asks TBB for.
constexpr int kMaxThreads = 4096;

using Clock = std::chrono::steady_clock;

double
secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool
finite(const openvdb::Vec3d& v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

/// Everything the per-pixel work reads, shared by all threads.
struct Frame {
    Camera camera;
    const openvdb::math::MapBase* map;  // index <-> world of the density grid
    openvdb::BBoxd box;                 // support box, index space
    double dt;                          // world step
    EmissionAbsorption medium;
    openvdb::Vec3d I0;
    int width, height;
    double offset;       // lattice offset within a step, when not jittered
    bool jitter;         // draw the offset per pixel instead
    std::uint64_t seed;  // of the jitter
};

/// splitmix64's finalizer: a well-mixed 64-bit hash of a 64-bit key.
std::uint64_t
mix64(std::uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// The jittered lattice offset of pixel (i, j), uniform in [0, 1): a pure function of the
/// seed and the pixel, so images stay bit-identical for any thread count.
double
jitterOffset(std::uint64_t seed, int i, int j)
{
    const std::uint64_t key = (std::uint64_t(std::uint32_t(j)) << 32) | std::uint32_t(i);
    return double(mix64(mix64(seed) ^ key) >> 11) * 0x1.0p-53;
}

/// The rules as kernels with one signature, chosen once per render.
template <typename RuleT>
struct PointKernel {
    template <typename ZetaT, typename SpansT, typename DensityF>
    static RayResult trace(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta,
                           const EmissionAbsorption& m)
    {
        return marchRay<RuleT>(ray, spans, density, zeta, m);
    }
};

struct LinearKernel {
    template <typename ZetaT, typename SpansT, typename DensityF>
    static RayResult trace(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& zeta,
                           const EmissionAbsorption& m)
    {
        return marchRayLinear(ray, spans, density, zeta, m);
    }
};

struct CellKernel {
    template <typename ZetaT, typename SpansT, typename DensityF>
    static RayResult trace(const RayLattice& ray, SpansT&& spans, DensityF&& density, const ZetaT& /*zeta*/,
                           const EmissionAbsorption& m)
    {
        return marchRayCells(ray, spans, density, m);
    }
};

/// @brief Integrate every pixel of the frame; Worker is copied once per thread and
/// provides RayResult trace(const RayLattice&).
template <typename WorkerT>
RenderStats
integrateImage(const Frame& f, const WorkerT& prototype, Image& image, const ProgressCallback& progress)
{
    tbb::enumerable_thread_specific<WorkerT> workers(prototype);
    tbb::enumerable_thread_specific<RenderStats> stats;
    const int tilesX = (f.width + kTileSize - 1) / kTileSize, tilesY = (f.height + kTileSize - 1) / kTileSize;
    const int tiles = tilesX * tilesY;
    std::atomic<int> done{0};

    tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& range) {
        WorkerT& worker = workers.local();
        RenderStats& s = stats.local();
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
            const int x1 = std::min(x0 + kTileSize, f.width), y1 = std::min(y0 + kTileSize, f.height);
            for (int j = y0; j < y1; ++j) {
                for (int i = x0; i < x1; ++i) {
                    const WorldRay w = f.camera.ray(i, j);
                    const openvdb::Vec3d o = f.map->applyInverseMap(w.origin);
                    const openvdb::Vec3d d = f.map->applyInverseJacobian(w.dir);
                    float* px = image.pixel(i, j);
                    ++s.rays;
                    double t0, t1;
                    if (!clipToBox(o, d, f.box, t0, t1)) {
                        px[0] = float(f.I0[0]), px[1] = float(f.I0[1]), px[2] = float(f.I0[2]), px[3] = 0.0f;
                        continue;
                    }
                    const double offset = f.jitter ? jitterOffset(f.seed, i, j) : f.offset;
                    RayLattice ray{o + d * t0, d, t1 - t0, f.dt, offset};
                    const RayResult r = worker.trace(ray);
                    ++s.raysHit;
                    s.samples += r.samples;
                    s.spans += r.spans;
                    s.terminated += r.terminated ? 1 : 0;
                    s.boxLength += ray.length;
                    s.spanLength += r.spanLength;
                    const openvdb::Vec3d rgb = r.C + f.I0 * r.T;
                    px[0] = float(rgb[0]), px[1] = float(rgb[1]), px[2] = float(rgb[2]), px[3] = float(r.alpha);
                }
            }
            const int n = ++done;
            if (progress) progress(double(n) / tiles);
        }
    });

    RenderStats total;
    for (const auto& s : stats) total += s;
    return total;
}

/// Sparse path: spans from the leaf-level walk, samples through the tree.
template <typename KernelT, typename ZetaT, template <typename> class SamplerT>
struct SparseWorker {
    SpanWalker walker;
    SamplerT<TreeVoxels> density;
    ZetaT zeta;
    EmissionAbsorption medium;

    RayResult trace(const RayLattice& ray)
    {
        walker.start(ray.entry, ray.dir, ray.length);
        return KernelT::trace(ray, walker, density, zeta, medium);
    }
};

/// Dense path: every lattice sample, through the dense copy.
template <typename KernelT, typename ZetaT, template <typename> class SamplerT>
struct DenseWorker {
    SamplerT<DenseVoxels> density;
    ZetaT zeta;
    EmissionAbsorption medium;

    RayResult trace(const RayLattice& ray)
    {
        return KernelT::trace(ray, WholeRay(ray.length), density, zeta, medium);
    }
};

template <typename KernelT, typename ZetaT, template <typename> class SamplerT>
RenderStats
renderWith(const DensityVolume& volume, const RenderSettings& s, const Frame& f, const ZetaT& zeta, Image& image,
           const ProgressCallback& progress, double& setupSeconds)
{
    const auto t0 = Clock::now();
    if (s.dense) {
        // The voxels the samplers can read inside the support box, plus their stencil reach.
        openvdb::CoordBBox box = volume.valueVoxels();
        box.expand(filterRadius(s.sampler) + 1);
        const DenseGrid dense(volume.grid(), box);
        setupSeconds = secondsSince(t0);
        const DenseWorker<KernelT, ZetaT, SamplerT> worker{SamplerT<DenseVoxels>(DenseVoxels(dense)), zeta, f.medium};
        return integrateImage(f, worker, image, progress);
    }
    const SpanTopology topology(volume.grid(), s.sampler);
    setupSeconds = secondsSince(t0);
    const SparseWorker<KernelT, ZetaT, SamplerT> worker{SpanWalker(topology),
                                                      SamplerT<TreeVoxels>(TreeVoxels(volume.grid().tree())),
                                                      zeta, f.medium};
    return integrateImage(f, worker, image, progress);
}

template <typename KernelT, typename ZetaT>
RenderStats
dispatchSampler(const DensityVolume& volume, const RenderSettings& s, const Frame& f, const ZetaT& zeta,
                Image& image, const ProgressCallback& progress, double& setupSeconds)
{
    if (s.sampler == SamplerKind::Nearest) {
        return renderWith<KernelT, ZetaT, NearestSampler>(volume, s, f, zeta, image, progress, setupSeconds);
    }
    return renderWith<KernelT, ZetaT, TrilinearSampler>(volume, s, f, zeta, image, progress, setupSeconds);
}

template <typename KernelT>
RenderStats
dispatchZeta(const DensityVolume& volume, const RenderSettings& s, const Frame& f, Image& image,
             const ProgressCallback& progress, double& setupSeconds)
{
    if (s.zeta == ZetaMode::Exact) {
        return dispatchSampler<KernelT>(volume, s, f, ExactZeta{}, image, progress, setupSeconds);
    }
    const auto t0 = Clock::now();
    const OpticalTable table(f.medium.sigmaPerValue * f.dt * std::max(0.0, double(volume.maxValue())), s.tableSize);
    const double tableSeconds = secondsSince(t0);
    RenderStats stats = dispatchSampler<KernelT>(volume, s, f, TableZeta{&table}, image, progress, setupSeconds);
    setupSeconds += tableSeconds;
    return stats;
}

std::string
str(const openvdb::Vec3d& v)
{
    std::ostringstream os;
    os << v[0] << "," << v[1] << "," << v[2];
    return os.str();
}

template <typename T>
std::string
str(T v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace

void
validate(const RenderSettings& s)
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide) {
        fail("--res " + str(s.width) + "x" + str(s.height) + ": each side must be 1 to " + str(kMaxImageSide));
    }
    if (!(s.stepVoxels > 0.0) || !std::isfinite(s.stepVoxels)) fail("--step " + str(s.stepVoxels) + ": must be > 0");
    if (!(s.extinction >= 0.0) || !std::isfinite(s.extinction)) {
        fail("--extinction " + str(s.extinction) + ": must be finite and >= 0");
    }
    if (!finite(s.emission)) fail("--emission " + str(s.emission) + ": must be finite");
    if (!finite(s.background)) fail("--background " + str(s.background) + ": must be finite");
    if (!(s.minTransmittance >= 0.0 && s.minTransmittance < 1.0)) {
        fail("--min-transmittance " + str(s.minTransmittance) + ": must be in [0, 1)");
    }
    if (s.tableSize < 1 || s.tableSize > kMaxTableSize) {
        fail("--table-size " + str(s.tableSize) + ": must be 1 to " + str(kMaxTableSize));
    }
    if (!(s.offset >= 0.0 && s.offset < 1.0)) fail("--offset " + str(s.offset) + ": must be in [0, 1)");
    if (s.quadrature == Quadrature::Exact && s.sampler != SamplerKind::Nearest) {
        fail("--quadrature exact integrates piecewise-constant voxels: it needs --sampler nearest");
    }
    if (s.threads < 0 || s.threads > kMaxThreads) {
        fail("--threads " + str(s.threads) + ": must be 0 (all cores) to " + str(kMaxThreads));
    }
    const CameraSettings& c = s.camera;
    if (!(c.fovDegrees > 0.0 && c.fovDegrees < 180.0)) fail("--fov " + str(c.fovDegrees) + ": must be in (0, 180)");
    if (c.orthoWidth && !(*c.orthoWidth > 0.0 && std::isfinite(*c.orthoWidth))) {
        fail("--ortho " + str(*c.orthoWidth) + ": must be > 0");
    }
    if (c.eye && !finite(*c.eye)) fail("--eye " + str(*c.eye) + ": must be finite");
    if (c.lookat && !finite(*c.lookat)) fail("--lookat " + str(*c.lookat) + ": must be finite");
    if (!finite(c.up) || !(c.up.length() > 0.0)) fail("--up " + str(c.up) + ": must be a non-zero vector");
}

RenderResult
render(const DensityVolume& volume, const RenderSettings& s, const ProgressCallback& progress)
{
    validate(s);
    RenderResult result;
    result.camera = Camera::resolve(s.camera, volume.worldBounds(), s.width, s.height);
    result.image = Image(s.width, s.height);

    Frame f{result.camera,
            volume.grid().transform().baseMap().get(),
            supportBox(volume.valueVoxels(), s.sampler),
            s.stepVoxels * volume.minVoxelSize(),
            EmissionAbsorption{s.extinction, s.emission, volume.grid().background(), s.minTransmittance},
            s.background,
            s.width,
            s.height,
            s.offset,
            s.jitter,
            s.seed};
    if (volume.valueVoxels().empty()) f.box = openvdb::BBoxd();  // nothing to hit

    const int threads = s.threads > 0 ? s.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    const auto t0 = Clock::now();
    double setupSeconds = 0.0;
    arena.execute([&] {
        switch (s.quadrature) {
        case Quadrature::Riemann:
            result.stats = dispatchZeta<PointKernel<RiemannRule>>(volume, s, f, result.image, progress, setupSeconds);
            break;
        case Quadrature::Max:
            result.stats = dispatchZeta<PointKernel<MaxRule>>(volume, s, f, result.image, progress, setupSeconds);
            break;
        case Quadrature::Linear:
            result.stats = dispatchZeta<LinearKernel>(volume, s, f, result.image, progress, setupSeconds);
            break;
        case Quadrature::Exact:
            // Step-free and exp per cell: no table to build, one sampler (validated nearest).
            result.stats = renderWith<CellKernel, ExactZeta, NearestSampler>(volume, s, f, ExactZeta{}, result.image,
                                                                           progress, setupSeconds);
            break;
        }
    });
    result.stats.setupSeconds = setupSeconds;
    result.stats.seconds = secondsSince(t0) - setupSeconds;
    result.stats.threads = threads;

    auto& md = result.image.metadata;
    md = {{"zeta:grid", volume.label()},
          {"zeta:sampler", s.sampler == SamplerKind::Nearest ? "nearest" : "trilinear"},
          {"zeta:quadrature", quadratureName(s.quadrature)},
          {"zeta:offset", s.jitter ? "jittered, seed " + str(s.seed) : str(s.offset)},
          {"zeta:zeta", s.zeta == ZetaMode::Exact ? "exact" : "table " + str(s.tableSize)},
          {"zeta:step", str(s.stepVoxels) + " voxels = " + str(f.dt) + " world units"},
          {"zeta:extinction", str(s.extinction)},
          {"zeta:emission", str(s.emission)},
          {"zeta:background", str(s.background)},
          {"zeta:minTransmittance", str(s.minTransmittance)},
          {"zeta:path", s.dense ? "dense" : "sparse"},
          {"zeta:camera", result.camera.describe()}};
    return result;
}

} // namespace zeta
