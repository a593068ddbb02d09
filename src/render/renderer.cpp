#include "render/renderer.h"

#include "core/error.h"
#include "core/format.h"
#include "render/aov.h"
#include "render/image_parts.h"
#include "render/kernels.h"
#include "render/render_budget.h"
#include "render/shadow_cache.h"
#include "scene/blackbody.h"
#include "vdb/dense_grid.h"
#include "vdb/leaf_bricks.h"
#include "vdb/span_topology.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace zeta {

namespace {

/// Largest image side zeta accepts, in pixels.
constexpr int kMaxImageSide = 1 << 16;
/// Largest 1 - zeta table, in intervals.
constexpr int kMaxTableSize = 1 << 24;
/// Most worker threads a render asks TBB for.
constexpr int kMaxThreads = 4096;
/// Intervals of the tables of emission and transfer functions over the grid's value range:
/// blackbody colour and piecewise-linear maps are smooth enough that linear interpolation
/// between 4097 nodes stays within 1e-6 relative of the function (blackbody_test pins it).
constexpr int kFieldTableSize = 4096;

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

openvdb::Vec3d
safeRatio(const openvdb::Vec3d& a, const openvdb::Vec3d& b)
{
    openvdb::Vec3d r(0.0);
    for (int c = 0; c < 3; ++c) r[c] = b[c] > 0.0 ? a[c] / b[c] : 0.0;
    return r;
}

bool
wants(const RenderSettings& s, const char* aov)
{
    for (const auto& a : s.aovs) {
        if (a == aov) return true;
    }
    return false;
}

/// Adds the EXR layers the settings ask for, zeroed, to @a image.
void
addAovLayers(Image& image, const RenderSettings& s, std::size_t lights)
{
    const std::size_t n = std::size_t(image.width) * image.height;
    auto add = [&](const std::string& name) { image.layers.emplace_back(name, std::vector<float>(n, 0.0f)); };
    auto addRgb = [&](const std::string& layer) {
        for (const char* ch : {"R", "G", "B"}) add(layer + "." + ch);
    };
    if (wants(s, "transmittance")) addRgb("transmittance");
    if (wants(s, "emission")) addRgb("emission");
    if (wants(s, "scatter")) {
        addRgb("scatter");
        if (lights > 1) {
            for (std::size_t l = 0; l < lights; ++l) addRgb("scatter_light" + std::to_string(l));
        }
    }
    if (wants(s, "depth")) {
        add("depth.Z");
        add("depth_mean.Z");
    }
    if (wants(s, "samples")) add("samples.Y");
}

/// The scene-dependent tables, owned for the length of the render.
struct Tables {
    std::unique_ptr<OpticalTable> optics;
    ValueTable<double> tfSigma;
    ValueTable<openvdb::Vec3d> emission;
};

/// Smallest and largest value of a grid, background included.
std::pair<double, double>
valueRange(const DensityVolume& v)
{
    return {std::min(0.0, double(v.minValue())), std::max(0.0, double(v.maxValue()))};
}

/// j as a function of the field's value, per the scene's mapping.
ValueTable<openvdb::Vec3d>
emissionTable(const VolumeScene& scene)
{
    const Medium& m = scene.medium;
    const auto [lo, hi] = valueRange(*scene.field);
    if (scene.fieldRole == VolumeScene::FieldRole::Emission) {
        // Linear in the value: one interval is exact.
        return ValueTable<openvdb::Vec3d>(lo, hi, 1, [&](double v) { return m.emissionColor * (m.emissionScale * v); });
    }
    const BlackbodyMapping& bb = *m.blackbody;
    return ValueTable<openvdb::Vec3d>(lo, hi, kFieldTableSize, [&](double v) {
        const double kelvin = v * bb.temperatureScale + bb.temperatureOffset;
        return (bb.normalize ? blackbodyColor(kelvin) : blackbodyRgb(kelvin)) * bb.intensity;
    });
}

/// The quadrature rules other than riemann integrate the grey constant-source model only.
void
checkRuleFits(const RenderSettings& s, const EffectSet& e)
{
    if (s.quadrature == Quadrature::Riemann) return;
    const bool greyConstantSource = !e.chromatic && !e.emission && !e.transfer && !e.lights;
    if (!greyConstantSource || !s.aovs.empty()) {
        throw InputError(std::string("--quadrature ") + quadratureName(s.quadrature) +
                         ": this rule is kept for the accuracy study's grey constant-source model; a scene with "
                         "lights, emission grids, a transfer function, RGB extinction or AOVs renders with riemann");
    }
}

} // namespace

void
validate(const RenderSettings& s)
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide) {
        fail("--res " + str(s.width) + "x" + str(s.height) + ": each side must be 1 to " + str(kMaxImageSide));
    }
    if (s.crop) checkCrop(*s.crop, s.width, s.height);
    if (!(s.stepVoxels > 0.0) || !std::isfinite(s.stepVoxels)) fail("--step " + str(s.stepVoxels) + ": must be > 0");
    if (!(s.shadowStepVoxels > 0.0) || !std::isfinite(s.shadowStepVoxels)) {
        fail("--shadow-step " + str(s.shadowStepVoxels) + ": must be > 0");
    }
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
    for (const auto& a : s.aovs) {
        if (!isAovName(a)) {
            std::string known;
            for (auto n : kAovNames) known += (known.empty() ? "" : ", ") + std::string(n);
            fail("--aov " + a + ": unknown layer (known: " + known + ")");
        }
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

namespace {

/// render(), inside the task arena of the settings' thread count.
RenderResult
renderInArena(const VolumeScene& scene, const RenderSettings& s, const RenderControl& control, int threads)
{
    scene.validate();
    const EffectSet effects = scene.effects();
    checkRuleFits(s, effects);

    const DensityVolume& volume = scene.density;
    const openvdb::math::Transform& transform = volume.grid().transform();
    const openvdb::CoordBBox valueVoxels = scene.valueVoxels();
    // Refuse what would need more memory or time than sensible before allocating any of it.
    Image probe;  // 0 pixels: counts the AOV channels only
    addAovLayers(probe, s, effects.lights ? scene.lights.size() : 0);
    checkBudget(estimateBudget(scene, s, probe.layers.size()), s, machineMemoryBytes());
    RenderResult result;
    result.camera = Camera::resolve(s.camera, worldBoxOf(valueVoxels, transform), s.width, s.height);
    result.image = s.crop ? Image(s.width, s.height, *s.crop) : Image(s.width, s.height);
    addAovLayers(result.image, s, effects.lights ? scene.lights.size() : 0);

    // The frame: camera, lattice and the medium in the density grid's index space.
    const Medium& m = scene.medium;
    KernelContext c;
    c.camera = result.camera;
    c.I0 = s.background;
    c.offset = s.offset;
    c.jitter = s.jitter;
    c.seed = s.seed;
    c.map = transform.baseMap().get();
    c.box = valueVoxels.empty() ? openvdb::BBoxd() : supportBox(valueVoxels, s.sampler);
    c.field = effects.emission ? &scene.field->grid() : nullptr;
    c.color = effects.tint ? scene.color.get() : nullptr;
    c.sampler = s.sampler;
    c.dt = s.stepVoxels * volume.minVoxelSize();
    c.minTransmittance = s.minTransmittance;
    c.sigmaPerValue = (m.sigmaA + m.sigmaS) * m.densityScale;
    c.backgroundDensity = volume.grid().background();
    c.constant.source = m.source;
    c.albedo = safeRatio(m.sigmaS, m.sigmaA + m.sigmaS);
    c.constant.ambient = c.albedo * scene.ambient;
    c.anisotropy = m.anisotropy;
    c.image = &result.image;
    c.control = &control;
    c.aovPerLight = wants(s, "scatter") && effects.lights && scene.lights.size() > 1;

    const auto tSetup = Clock::now();
    Tables tables;
    double maxSigma = maxChannel(c.sigmaPerValue);
    const auto [densityLo, densityHi] = valueRange(volume);
    if (effects.transfer) {
        const TransferFunction& tf = *scene.transferFunction;
        const double scale = m.densityScale;
        tables.tfSigma = ValueTable<double>(densityLo, densityHi, kFieldTableSize,
                                            [&](double v) { return tf.extinctionAt(v * scale); });
        tables.emission = ValueTable<openvdb::Vec3d>(densityLo, densityHi, kFieldTableSize, [&](double v) {
            return tf.colorAt(v * scale) * tf.extinctionAt(v * scale);
        });
        c.tfSigma = &tables.tfSigma;
        c.emission = &tables.emission;
        maxSigma = 0.0;
        for (const auto& [value, sigma] : tf.extinction) maxSigma = std::max(maxSigma, sigma);
    } else if (effects.emission) {
        tables.emission = emissionTable(scene);
        c.emission = &tables.emission;
        c.backgroundEmission = tables.emission(scene.field->grid().background());
    }
    if (s.zeta == ZetaMode::Table) {
        const double maxValue = effects.transfer ? 1.0 : std::max(0.0, densityHi);
        tables.optics = std::make_unique<OpticalTable>(maxSigma * c.dt * maxValue, s.tableSize);
        c.zeta = TableZeta{tables.optics.get()};
    }

    // Lights in index space; directional ones get a shadow cache in cache mode.
    if (effects.lights) {
        for (const Light& light : scene.lights) {
            IndexLight l;
            l.directional = light.type == Light::Type::Directional;
            l.radiance = light.color * light.intensity;
            if (l.directional) {
                l.toLightWorld = light.direction.unitSafe();
                l.toLightIndex = c.map->applyInverseJacobian(l.toLightWorld);
            } else {
                l.positionIndex = c.map->applyInverseMap(light.position);
            }
            c.lights.push_back(l);
        }
        c.shadowDt = s.shadowStepVoxels * volume.minVoxelSize();
        // Past this density integral every channel's transmittance is below minTransmittance.
        double sigmaMin = std::numeric_limits<double>::infinity();
        for (int ch = 0; ch < 3; ++ch) {
            if (c.sigmaPerValue[ch] > 0.0) sigmaMin = std::min(sigmaMin, c.sigmaPerValue[ch]);
        }
        c.shadowStopDepth = s.minTransmittance > 0.0 ? -std::log(s.minTransmittance) / sigmaMin
                                                     : std::numeric_limits<double>::infinity();
    }

    // The skip structure, or the dense copies.
    std::unique_ptr<SpanTopology> topology;
    std::unique_ptr<DenseGrid> denseDensity, denseField;
    std::unique_ptr<LeafBricks> densityBricks, fieldBricks;
    std::vector<std::unique_ptr<LazyVoxelCache>> caches;
    std::vector<const openvdb::FloatGrid*> spanGrids{&volume.grid()};
    if (c.field) spanGrids.push_back(c.field);
    const bool needTopology = !s.dense || (effects.lights && s.shadows == ShadowMode::Cache);
    // Setup phases check the token between them: each takes at most about a second.
    control.check();
    if (needTopology) topology = std::make_unique<SpanTopology>(spanGrids, s.sampler);
    control.check();
    if (s.dense) {
        // The voxels the samplers can read inside the support box, plus their stencil reach.
        openvdb::CoordBBox box = valueVoxels;
        box.expand(filterRadius(s.sampler) + 1);
        denseDensity = std::make_unique<DenseGrid>(volume.grid(), box);
        if (c.field) denseField = std::make_unique<DenseGrid>(*c.field, box);
        c.denseDensity = denseDensity.get();
        c.denseField = denseField.get();
    } else {
        c.topology = topology.get();
        // The sparse path's stencils; the dense path (and its shadow caches) read the copies.
        densityBricks = std::make_unique<LeafBricks>(volume.grid().tree(), &topology->mask().tree());
        control.check();
        if (c.field) fieldBricks = std::make_unique<LeafBricks>(c.field->tree(), &topology->mask().tree());
        c.densityBricks = densityBricks.get();
        c.fieldBricks = fieldBricks.get();
        // Lights meet a non-zero background: the gaps' in-scattering varies, so walk them.
        c.wholeRays = effects.lights && c.backgroundDensity != 0.0;
    }
    if (effects.lights && s.shadows == ShadowMode::Cache && !topology->empty()) {
        for (IndexLight& l : c.lights) {
            if (!l.directional) continue;
            l.cache = int(caches.size());
            caches.push_back(makeShadowCache(*topology));
            c.shadowCaches.push_back(caches.back().get());
        }
    }
    const double setupSeconds = secondsSince(tSetup);
    control.check();

    const bool aovs = !s.aovs.empty();
    const LightKind shadows = s.shadows == ShadowMode::Cache ? LightKind::Cached : LightKind::Exact;
    const auto t0 = Clock::now();
    if (effects.transfer) {
        result.stats = runTransferFunction(c, aovs);
    } else if (effects.lights) {
        result.stats = effects.chromatic ? runSingleScatteringRgb(c, effects, shadows, aovs)
                                         : runSingleScatteringGrey(c, effects, shadows, aovs);
    } else {
        result.stats = runEmissionAbsorption(c, effects, s.quadrature, aovs);
    }
    result.stats.seconds = secondsSince(t0);
    control.check();  // the kernel skipped its remaining tiles: the image is incomplete
    result.stats.setupSeconds = setupSeconds;
    result.stats.threads = threads;
    result.stats.effects = effects.describe(scene);

    auto& md = result.image.metadata;
    md = {{"zeta:grid", volume.label()},
          {"zeta:effects", result.stats.effects},
          {"zeta:sampler", s.sampler == SamplerKind::Nearest ? "nearest" : "trilinear"},
          {"zeta:quadrature", quadratureName(s.quadrature)},
          {"zeta:offset", s.jitter ? "jittered, seed " + str(s.seed) : str(s.offset)},
          {"zeta:zeta", s.zeta == ZetaMode::Exact ? "exact" : "table " + str(s.tableSize)},
          {"zeta:step", str(s.stepVoxels) + " voxels = " + str(c.dt) + " world units"},
          {"zeta:absorption", str(m.sigmaA)},
          {"zeta:scattering", str(m.sigmaS)},
          {"zeta:source", str(m.source)},
          {"zeta:background", str(s.background)},
          {"zeta:minTransmittance", str(s.minTransmittance)},
          {"zeta:path", s.dense ? "dense" : "sparse"},
          {"zeta:camera", result.camera.describe()}};
    if (effects.lights) {
        md.emplace_back("zeta:shadows", std::string(s.shadows == ShadowMode::Cache ? "cache" : "exact") + ", step " +
                                            str(s.shadowStepVoxels) + " voxels");
    }
    return result;
}

} // namespace

RenderResult
render(const VolumeScene& scene, const RenderSettings& s, const RenderControl& control)
{
    validate(s);
    const int threads = s.threads > 0 ? s.threads : tbb::this_task_arena::max_concurrency();
    // Why setup inside the arena too: its parallel loops (bricks, mask dilation, dense
    // copies) would otherwise take every core whatever the settings' thread count says.
    tbb::task_arena arena(threads);
    RenderResult result;
    arena.execute([&] { result = renderInArena(scene, s, control, threads); });
    return result;
}

} // namespace zeta
