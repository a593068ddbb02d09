/// @file micro_benchmarks.cpp
/// @brief Google Benchmark micro-benchmarks of the inner pieces: the span walk, the density
/// samplers, the telescoped density sums and an emitting medium's product/sum (scalar and
/// SIMD), vdb_render's primary samples and shadow rays in SIMD lanes and the opacity table. Not tests:
/// tools/bench.sh runs them.
///
///   build/bench/zeta_micro_bench [--benchmark_filter=REGEX]
///
/// Every case reads assets/smoke1.vdb (ZETA_REPO_ASSETS) along the same pseudo-random rays
/// through its box, so the rates compare. Cycles are the time-stamp counter's (__rdtsc), which
/// ticks at the CPU's nominal rate whatever its clock: they compare within one machine.

#include "core/convention.h"
#include "core/ray_box.h"
#include "integrate/optical_table.h"
#include "integrate/depth_march.h"
#include "integrate/quadrature.h"
#include "integrate/value_table.h"
#include "render/emission_run_medium.h"
#include "simd/simd_level.h"
#include "support/tree_voxels.h"
#include "vdb/brick_run_sampler.h"
#include "vdb/dense_grid.h"
#include "vdb/density_volume.h"
#include "vdb/leaf_bricks.h"
#include "vdb/leaf_occupancy.h"
#include "vdb/samplers.h"
#include "vdb/span_topology.h"
#include "vdb/span_walker.h"

#include <benchmark/benchmark.h>
#include <x86intrin.h>
#include <openvdb/tools/Interpolation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using openvdb::Vec3d;

/// A ray through the volume's support box, clipped to it (index space).
struct BoxRay {
    Vec3d entry, dir;
    double length;
};

/// The volume, its skip structures and a fixed set of rays through it, loaded once.
struct Fixture {
    static constexpr int kRays = 4096;
    /// Samples per voxel of ray length: the renderer's default step of half a voxel.
    static constexpr double kStepVoxels = 0.5;

    std::unique_ptr<zeta::DensityVolume> volume;
    std::unique_ptr<zeta::SpanTopology> topology;
    std::unique_ptr<zeta::LeafBricks> bricks;
    std::unique_ptr<zeta::DenseGrid> dense;
    std::vector<BoxRay> rays;

    Fixture()
    {
        openvdb::initialize();
        volume = std::make_unique<zeta::DensityVolume>(zeta::DensityVolume::load(
            std::string(ZETA_REPO_ASSETS) + "/smoke1.vdb", "", zeta::BadVoxelPolicy::Refuse));
        const openvdb::FloatGrid& grid = volume->grid();
        topology = std::make_unique<zeta::SpanTopology>(grid, zeta::SamplerKind::Trilinear);
        bricks = std::make_unique<zeta::LeafBricks>(grid.tree(), &topology->mask().tree());
        openvdb::CoordBBox box = volume->valueVoxels();
        box.expand(2);
        dense = std::make_unique<zeta::DenseGrid>(grid, box);
        // Rays from points on a sphere around the box toward points inside it.
        const openvdb::BBoxd support = zeta::supportBox(volume->valueVoxels(), zeta::SamplerKind::Trilinear);
        const Vec3d centre = support.getCenter(), half = support.extents() * 0.5;
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        while (int(rays.size()) < kRays) {
            Vec3d from(u(rng), u(rng), u(rng));
            if (from.lengthSqr() < 1e-6) continue;
            from = centre + from.unit() * (2.0 * half.length());
            const Vec3d to = centre + Vec3d(u(rng) * half[0], u(rng) * half[1], u(rng) * half[2]) * 0.5;
            const Vec3d dir = (to - from).unit();
            double t0, t1;
            if (!zeta::clipToBox(from, dir, support, t0, t1)) continue;
            rays.push_back(BoxRay{from + dir * t0, dir, t1 - t0});
        }
    }

    static Fixture& get()
    {
        static Fixture f;
        return f;
    }
};

/// Spans of every ray: the leaf-level skip structure's cost per span.
void
BM_SpanWalk(benchmark::State& state)
{
    Fixture& f = Fixture::get();
    zeta::SpanWalker walker(*f.topology);
    std::int64_t spans = 0;
    double length = 0.0;
    std::uint64_t ticks = 0;
    for (auto _ : state) {
        const std::uint64_t t0 = __rdtsc();
        for (const BoxRay& r : f.rays) {
            walker.start(r.entry, r.dir, r.length);
            while (auto s = walker.next()) {
                ++spans;
                length += s->t1 - s->t0;
            }
        }
        ticks += __rdtsc() - t0;
    }
    benchmark::DoNotOptimize(length);
    state.counters["cycles/ray"] = double(ticks) / (double(state.iterations()) * double(f.rays.size()));
    state.counters["spans/s"] = benchmark::Counter(double(spans), benchmark::Counter::kIsRate);
    state.counters["rays/s"] = benchmark::Counter(double(state.iterations()) * f.rays.size(),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SpanWalk)->Unit(benchmark::kMillisecond);

/// Trilinear samples every half voxel along every ray (whole box, no skipping).
template <typename SampleF>
void
sampleRays(benchmark::State& state, SampleF&& sample)
{
    Fixture& f = Fixture::get();
    std::int64_t samples = 0;
    double sum = 0.0;
    std::uint64_t ticks = 0;
    for (auto _ : state) {
        const std::uint64_t t0 = __rdtsc();
        for (const BoxRay& r : f.rays) {
            const double dt = Fixture::kStepVoxels;
            for (double t = 0.5 * dt; t < r.length; t += dt) {
                sum += sample(r.entry + r.dir * t);
                ++samples;
            }
        }
        ticks += __rdtsc() - t0;
    }
    benchmark::DoNotOptimize(sum);
    state.counters["samples/s"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
    state.counters["cycles/sample"] = double(ticks) / double(samples);
}

/// OpenVDB's BoxSampler through a ValueAccessor: the generic path vdb_render takes.
void
BM_Sampler_BoxSamplerAccessor(benchmark::State& state)
{
    openvdb::FloatGrid::ConstAccessor acc = Fixture::get().volume->grid().getConstAccessor();
    sampleRays(state, [&](const Vec3d& p) { return double(openvdb::tools::BoxSampler::sample(acc, p)); });
}
BENCHMARK(BM_Sampler_BoxSamplerAccessor)->Unit(benchmark::kMillisecond);

/// zeta's trilinear sampler, eight accessor lookups per sample.
void
BM_Sampler_TreeVoxels(benchmark::State& state)
{
    zeta::TrilinearSampler<zeta::TreeVoxels> s{zeta::TreeVoxels(Fixture::get().volume->grid().tree())};
    sampleRays(state, [&](const Vec3d& p) { return s(p); });
}
BENCHMARK(BM_Sampler_TreeVoxels)->Unit(benchmark::kMillisecond);

/// zeta's sparse path: stencils from the padded leaf bricks.
void
BM_Sampler_LeafBricks(benchmark::State& state)
{
    zeta::TrilinearSampler<zeta::BrickVoxels> s{zeta::BrickVoxels(*Fixture::get().bricks)};
    sampleRays(state, [&](const Vec3d& p) { return s(p); });
}
BENCHMARK(BM_Sampler_LeafBricks)->Unit(benchmark::kMillisecond);

/// The dense reference copy: a flat array.
void
BM_Sampler_Dense(benchmark::State& state)
{
    zeta::TrilinearSampler<zeta::DenseVoxels> s{zeta::DenseVoxels(*Fixture::get().dense)};
    sampleRays(state, [&](const Vec3d& p) { return s(p); });
}
BENCHMARK(BM_Sampler_Dense)->Unit(benchmark::kMillisecond);

/// A run of lattice samples [k0, k1) of one ray inside one of its spans.
struct SampleRun {
    zeta::RayLattice ray;
    std::int64_t k0, k1;
};

/// The runs of lattice samples, at half a voxel, that the fixture rays' spans hold (as the
/// marches take them), found once.
const std::vector<SampleRun>&
spanRuns()
{
    static const std::vector<SampleRun> runs = [] {
        Fixture& f = Fixture::get();
        std::vector<SampleRun> out;
        zeta::SpanWalker walker(*f.topology);
        for (const BoxRay& r : f.rays) {
            const zeta::RayLattice ray{r.entry, r.dir, r.length, Fixture::kStepVoxels, 0.5};
            walker.start(ray.entry, ray.dir, ray.length);
            std::int64_t next = 0;
            while (auto span = walker.next()) {
                const auto [k0, k1] = ray.samplesIn(*span, next, ray.fullSteps());
                if (k1 > k0) out.push_back(SampleRun{ray, k0, k1});
                next = k1;
            }
        }
        return out;
    }();
    return runs;
}

/// @brief Times @a run over spanRuns(): run(SampleRun) returns the samples it took and adds
/// what it computed to a sum kept from the optimizer; counts samples per second and TSC
/// cycles per sample (the time-stamp counter ticks at the CPU's nominal rate). The spans'
/// walk is outside the count (BM_SpanWalk).
template <typename RunF>
void
timeRuns(benchmark::State& state, RunF&& run)
{
    const std::vector<SampleRun>& runs = spanRuns();
    std::int64_t samples = 0;
    double sum = 0.0;
    std::uint64_t ticks = 0;
    for (auto _ : state) {
        const std::uint64_t t0 = __rdtsc();
        for (const SampleRun& r : runs) samples += run(r, sum);
        ticks += __rdtsc() - t0;
    }
    benchmark::DoNotOptimize(sum);
    state.counters["samples/s"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
    state.counters["cycles/sample"] = double(ticks) / double(samples);
}

/// The telescoped march's density sums (depth_march.h's sumSamples) with @a sampler.
template <typename SamplerT>
void
sumRays(benchmark::State& state, SamplerT& sampler)
{
    timeRuns(state, [&](const SampleRun& run, double& sum) {
        std::int64_t taken = 0;
        sum += zeta::sumSamples(sampler, run.ray, run.k0, run.k1, std::numeric_limits<double>::infinity(), taken);
        return taken;
    });
}

/// The scalar stencils of the bricks, one sample at a time (--simd off).
void
BM_SumSamples_Scalar(benchmark::State& state)
{
    zeta::TrilinearSampler<zeta::BrickVoxels> s{zeta::BrickVoxels(*Fixture::get().bricks)};
    sumRays(state, s);
}
BENCHMARK(BM_SumSamples_Scalar)->Unit(benchmark::kMillisecond);

/// Marks @a state skipped where the CPU lacks @a form's instructions; returns whether it did.
bool
skipWithout(zeta::SimdMode form, benchmark::State& state)
{
    if (zeta::simdSupported(form)) return false;
    state.SkipWithError("this CPU lacks the instructions");
    return true;
}

/// The same sums in SIMD lanes (BrickRunSampler), where the CPU has the form.
void
BM_SumSamples_Simd(benchmark::State& state, zeta::SimdMode form)
{
    if (skipWithout(form, state)) return;
    zeta::BrickRunSampler s(*Fixture::get().bricks, zeta::sumBrickRunFor(form));
    sumRays(state, s);
}
BENCHMARK_CAPTURE(BM_SumSamples_Simd, avx2, zeta::SimdMode::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SumSamples_Simd, avx512, zeta::SimdMode::Avx512)->Unit(benchmark::kMillisecond);

/// @brief The product/sum of an emitting medium (emission_run_medium.h) over spanRuns(): the
/// density emits through a table that is not linear in it, sigma 0.5 per unit density, the
/// opacity table of the renderer's default size; each run from T = 1. Through @a march:
/// marchSamples (SIMD) or the scalar march's sample by sample.
template <typename MarchF>
void
emitRuns(benchmark::State& state, MarchF&& march)
{
    timeRuns(state, [&](const SampleRun& run, double& sum) {
        zeta::RayResult r;
        march(run, r);
        sum += r.C[0] + r.alpha;
        return std::int64_t(r.samples);
    });
}

/// The emitting medium's parts: the emission and opacity tables and the scalar medium.
struct EmittingMedium {
    static constexpr double kSigma = 0.5, kMinTransmittance = 1e-6;
    static constexpr int kTableSize = 4096;
    zeta::OpticalTable opacity{zeta::TableZeta::kThickStepDepth, kTableSize};
    zeta::TableZeta zeta{&opacity};
    zeta::ValueTable<Vec3d> j{0.0, 1.0, 256, [](double v) { return Vec3d(v * v, v, std::sqrt(v)); }};

    zeta::EmissionRunMedium<zeta::EmissionSource::Density, false>::Scalar scalar() const
    {
        return {zeta::TrilinearSampler<zeta::BrickVoxels>(zeta::BrickVoxels(*Fixture::get().bricks)),
                zeta::LinearExtinction<double>{kSigma}, zeta::DensityEmission{&j}, zeta::NoLights{},
                zeta::ConstantTerms{}, 0.0, Vec3d(0.0)};
    }
};

/// The scalar march's product/sum, one sample at a time (--simd off).
void
BM_EmissionRun_Scalar(benchmark::State& state)
{
    const EmittingMedium e;
    auto medium = e.scalar();
    zeta::NoAovs none;
    emitRuns(state, [&](const SampleRun& run, zeta::RayResult& r) {
        for (std::int64_t k = run.k0; k < run.k1; ++k) {
            ++r.samples;
            if (zeta::detail::marchSample<zeta::RiemannRule>(r, medium, run.ray, k, e.zeta,
                                                              EmittingMedium::kMinTransmittance, none)) {
                break;
            }
        }
    });
}
BENCHMARK(BM_EmissionRun_Scalar)->Unit(benchmark::kMillisecond);

/// The same product/sum in SIMD lanes, where the CPU has the form.
void
BM_EmissionRun_Simd(benchmark::State& state, zeta::SimdMode form)
{
    if (skipWithout(form, state)) return;
    const EmittingMedium e;
    const zeta::EmissionRun shared =
        zeta::emissionRunOf(*Fixture::get().bricks, nullptr, e.zeta, &e.j, EmittingMedium::kSigma, Vec3d(0.0));
    zeta::EmissionRunMedium<zeta::EmissionSource::Density, false> medium(e.scalar(), shared,
                                                                          zeta::marchEmissionRunFor(form));
    emitRuns(state, [&](const SampleRun& run, zeta::RayResult& r) {
        medium.marchSamples<zeta::RiemannRule>(run.ray, run.k0, run.k1, e.zeta, EmittingMedium::kMinTransmittance, r);
    });
}
BENCHMARK_CAPTURE(BM_EmissionRun_Simd, avx2, zeta::SimdMode::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EmissionRun_Simd, avx512, zeta::SimdMode::Avx512)->Unit(benchmark::kMillisecond);

/// The grid's bricks made without extra blocks (the vdb_render model's table), every leaf's
/// filled beforehand, so that the lanes never hand a sample back.
std::unique_ptr<zeta::LeafBricks>
filledBricks(const openvdb::FloatGrid& grid)
{
    auto bricks = std::make_unique<zeta::LeafBricks>(grid.tree());
    zeta::BrickVoxels fill(*bricks);
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
        float v[8];
        fill.stencil(leaf->origin(), v);
    }
    return bricks;
}

/// The entry of @a table for the block of index point @a p's cell, -1 outside the table.
std::int32_t
entryOfCell(const zeta::BrickTable& table, const Vec3d& p)
{
    int b[3];
    for (int a = 0; a < 3; ++a) {
        b[a] = (int(std::floor(p[a])) >> 3) - table.origin[a];
        if (b[a] < 0 || b[a] >= table.dim[a]) return -1;
    }
    return table.entries[(std::int64_t(b[0]) * table.dim[1] + b[1]) * table.dim[2] + b[2]];
}

/// @brief vdb_render's primary samples (--model vdb_render) in SIMD lanes: BoxSampler's value
/// every voxel along every fixture ray, in the runs of points whose cell's brick is filled
/// (the spans the tracer samples), 16 points a call as the tracer passes them; cycles per sample.
void
BM_BoxSamples_Simd(benchmark::State& state, zeta::SimdMode form)
{
    if (skipWithout(form, state)) return;
    Fixture& f = Fixture::get();
    const openvdb::FloatGrid& grid = f.volume->grid();
    const std::unique_ptr<zeta::LeafBricks> bricks = filledBricks(grid);
    const zeta::BrickTable table = bricks->table();
    constexpr int kChunk = 16;
    struct Run {
        const BoxRay* ray;
        std::vector<double> t;
    };
    std::vector<Run> runs;
    std::size_t points = 0;
    for (const BoxRay& r : f.rays) {
        // A point outside the filled bricks ends the ray's current run.
        runs.push_back(Run{&r, {}});
        for (double t = 0.5; t < r.length; t += 1.0) {
            if (entryOfCell(table, r.entry + r.dir * t) >= 0) {
                runs.back().t.push_back(t);
                ++points;
            } else if (!runs.back().t.empty()) {
                runs.push_back(Run{&r, {}});
            }
        }
    }
    const zeta::SampleBoxPoints sample = zeta::sampleBoxPointsFor(form);
    std::vector<double> d(kChunk);
    double sum = 0.0;
    std::uint64_t ticks = 0;
    for (auto _ : state) {
        const std::uint64_t t0 = __rdtsc();
        for (const Run& run : runs) {
            const BoxRay& r = *run.ray;
            for (std::size_t i = 0; i < run.t.size(); i += kChunk) {
                const int n = int(std::min<std::size_t>(kChunk, run.t.size() - i));
                const zeta::BoxSamplePoints p{table, {r.entry[0], r.entry[1], r.entry[2]}, {r.dir[0], r.dir[1], r.dir[2]},
                                              run.t.data() + i, n};
                if (sample(p, d.data()) != n) {
                    state.SkipWithError("a point met a block the table cannot serve");
                    return;
                }
                sum += d[0];
            }
        }
        ticks += __rdtsc() - t0;
    }
    benchmark::DoNotOptimize(sum);
    state.counters["cycles/sample"] = double(ticks) / (double(state.iterations()) * double(points));
    state.counters["samples"] = double(points);
}
BENCHMARK_CAPTURE(BM_BoxSamples_Simd, avx2, zeta::SimdMode::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoxSamples_Simd, avx512, zeta::SimdMode::Avx512)->Unit(benchmark::kMillisecond);

/// @brief vdb_render's shadow rays (--model vdb_render) in SIMD lanes: a ray toward the light
/// (0.3, 0.3, 0) from every voxel step of every fixture ray where the density reaches the
/// cutoff, vdb_render's shadow step 3 and gain 0.2, over bricks made without extra blocks and
/// filled beforehand; cycles per lattice point sampled (the kernel counts them).
void
BM_ShadowRays_Simd(benchmark::State& state, zeta::SimdMode form)
{
    if (skipWithout(form, state)) return;
    Fixture& f = Fixture::get();
    const openvdb::FloatGrid& grid = f.volume->grid();
    const std::unique_ptr<zeta::LeafBricks> bricks = filledBricks(grid);
    constexpr double kStep = 3.0, kGain = 0.2, kCutoff = 0.005;
    const Vec3d light = Vec3d(0.3, 0.3, 0.0).unit();
    const openvdb::CoordBBox box = zeta::intersectorBox(grid.tree());
    std::vector<zeta::ShadowRay> rays;
    for (const BoxRay& r : f.rays) {
        for (double t = 0.5; t < r.length; t += 1.0) {
            const Vec3d p = r.entry + r.dir * t;
            if (openvdb::tools::BoxSampler::sample(grid.tree(), p) < kCutoff) continue;
            openvdb::math::Ray<double> ray(p, light);
            if (!ray.clip(box)) continue;
            rays.push_back(zeta::ShadowRay{{p[0], p[1], p[2]}, std::ceil(ray.t0() / kStep), ray.t1()});
        }
    }
    const zeta::ShadowLight s{bricks->table(), {light[0], light[1], light[2]}, kStep, kGain, kCutoff,
                              std::log(kCutoff / 3.0) / (2.0 * -1.6)};
    const zeta::MarchShadowRays march = zeta::marchShadowRaysFor(form);
    std::vector<double> depth(rays.size());
    std::uint64_t ticks = 0, samples = 0;
    for (auto _ : state) {
        zeta::ShadowLanes lanes;
        zeta::startShadowLanes(lanes);
        const std::uint64_t t0 = __rdtsc();
        march(s, rays.data(), int(rays.size()), depth.data(), lanes);
        ticks += __rdtsc() - t0;
        if (lanes.blocked != 0) {
            state.SkipWithError("a lane met a block the table cannot serve");
            return;
        }
        samples += std::uint64_t(lanes.samples);
    }
    benchmark::DoNotOptimize(depth.data());
    state.counters["cycles/sample"] = double(ticks) / double(samples);
    state.counters["rays"] = double(rays.size());
}
BENCHMARK_CAPTURE(BM_ShadowRays_Simd, avx2, zeta::SimdMode::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ShadowRays_Simd, avx512, zeta::SimdMode::Avx512)->Unit(benchmark::kMillisecond);

/// Per-step opacities 1 - zeta for depths spread over the table's range.
template <typename OpacityF>
void
opacities(benchmark::State& state, OpacityF&& opacity)
{
    constexpr int kDepths = 1 << 16;
    std::vector<double> x(kDepths);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0.0, 0.6);
    for (double& v : x) v = u(rng);
    double sum = 0.0;
    std::uint64_t ticks = 0;
    for (auto _ : state) {
        const std::uint64_t t0 = __rdtsc();
        for (double v : x) sum += opacity(v);
        ticks += __rdtsc() - t0;
    }
    benchmark::DoNotOptimize(sum);
    state.counters["cycles/lookup"] = double(ticks) / (double(state.iterations()) * kDepths);
    state.counters["lookups/s"] = benchmark::Counter(double(state.iterations()) * kDepths, benchmark::Counter::kIsRate);
}

/// The 4096-interval table the renderer uses by default.
void
BM_OpacityTable(benchmark::State& state)
{
    const zeta::OpticalTable table(0.6, 4096);
    const zeta::TableZeta zeta{&table};
    opacities(state, [&](double x) { return zeta.oneMinusZeta(x); });
}
BENCHMARK(BM_OpacityTable);

/// An expm1 per step, what --zeta exact costs.
void
BM_OpacityExpm1(benchmark::State& state)
{
    const zeta::ExactZeta zeta;
    opacities(state, [&](double x) { return zeta.oneMinusZeta(x); });
}
BENCHMARK(BM_OpacityExpm1);

} // namespace

BENCHMARK_MAIN();
