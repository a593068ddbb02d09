#include "render/renderer.h"

#include "core/format.h"
#include "core/stopwatch.h"
#include "render/arena.h"
#include "render/deep_pixel.h"
#include "render/kernels.h"
#include "render/path_setup.h"
#include "render/render_budget.h"
#include "render/shadow_cache.h"
#include "render/settings_fit.h"
#include "render/shadow_map.h"
#include "render/velocity_field.h"
#include "scene/blackbody.h"
#include "simd/simd_level.h"
#include "vdb/dense_grid.h"
#include "vdb/leaf_bricks.h"
#include "vdb/span_topology.h"
#include "zeta/error.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"
#include "zeta/options.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace zeta {

namespace {

/// Intervals of the tables of emission and transfer functions over the grid's value range:
/// blackbody colour and piecewise-linear maps are smooth enough that linear interpolation
/// between 4097 nodes stays within 1e-6 relative of the function (blackbody_test pins it).
constexpr int kFieldTableSize = 4096;

openvdb::Vec3d
safeRatio(const openvdb::Vec3d& a, const openvdb::Vec3d& b)
{
    openvdb::Vec3d r(0.0);
    for (int c = 0; c < 3; ++c) r[c] = b[c] > 0.0 ? a[c] / b[c] : 0.0;
    return r;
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
    if (asksFor(s, "transmittance")) addRgb("transmittance");
    if (asksFor(s, "emission")) addRgb("emission");
    if (asksFor(s, "scatter")) {
        addRgb("scatter");
        if (lights > 1) {
            for (std::size_t l = 0; l < lights; ++l) addRgb("scatter_light" + std::to_string(l));
        }
    }
    if (asksFor(s, "depth")) {
        add("depth.Z");
        add("depth_mean.Z");
    }
    if (asksFor(s, "samples")) add("samples.Y");
    if (asksFor(s, "variance")) addRgb("variance");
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

} // namespace

namespace {

/// The owned side structures a kernel context points into, for the length of the render.
struct FrameResources {
    Tables tables;
    std::unique_ptr<SpanTopology> topology;
    std::unique_ptr<DenseGrid> denseDensity, denseField;
    std::unique_ptr<LeafBricks> densityBricks, fieldBricks;
    std::vector<std::unique_ptr<LazyVoxelCache>> caches;
    std::vector<std::unique_ptr<ShadowMap>> maps;
    std::unique_ptr<MajorantGrid> majorants;
};

/// The frame: camera and lattice, in the density grid's index space (the image comes after the
/// setup: imageOf).
void
frameOf(KernelContext& c, RenderResult& result, const VolumeScene& scene, const RenderSettings& s,
        const EffectSet& effects, const RenderControl& control)
{
    const DensityVolume& volume = scene.density;
    const openvdb::math::Transform& transform = volume.grid().transform();
    const openvdb::CoordBBox valueVoxels = scene.valueVoxels();
    result.camera = Camera::resolve(s.camera, worldBoxOf(valueVoxels, transform), s.width, s.height);
    c.camera = result.camera;
    c.I0 = s.background;
    c.clipNear = s.camera.clipNear;
    c.clipFar = s.camera.clipFar;
    c.offset = s.offset;
    c.jitter = s.jitter;
    c.seed = s.seed;
    c.map = transform.baseMap().get();
    c.box = valueVoxels.empty() ? openvdb::BBoxd() : supportBox(valueVoxels, s.sampler);
    // A moving medium reaches past its voxels by as far as it moves in the shutter.
    const double reach = motionReach(scene, s);
    if (reach > 0.0 && !c.box.empty()) c.box.expand(std::ceil(reach));
    if (reach > 0.0) {
        c.velocity = scene.velocity.get();
        c.motionReach = reach;
        for (int a = 0; a < 3; ++a) {
            openvdb::Vec3d e(0.0);
            e[a] = 1.0;
            const openvdb::Vec3d column = transform.baseMap()->applyInverseJacobian(e);
            for (int r = 0; r < 3; ++r) c.velocityToIndex(r, a) = column[r];
        }
        c.shutterOpen = s.motion.open;
        c.shutterClose = s.motion.close;
        c.fps = s.motion.fps;
        c.motionSamples = s.motion.samples;
    }
    pathMatricesOf(c, *transform.baseMap());
    c.path = s.path;
    c.sampler = s.sampler;
    c.simd = resolveSimd(s.simd);
    c.sumBrickRun = sumBrickRunFor(c.simd);
    c.marchEmissionRun = marchEmissionRunFor(c.simd);
    c.dt = s.stepVoxels * volume.minVoxelSize();
    c.minTransmittance = s.minTransmittance;
    c.image = &result.image;
    c.control = &control;
    c.aovPerLight = asksFor(s, "scatter") && effects.lights && scene.lights.size() > 1;
}

/// @brief The image with its AOV layers, zeroed.
/// @details Why after the setup: the setup's temporaries (the span mask of a production cache)
/// are freed by then, so the image's memory does not add to theirs at the process's peak.
void
imageOf(KernelContext& c, RenderResult& result, const VolumeScene& scene, const RenderSettings& s,
        const EffectSet& effects)
{
    const std::size_t lights = effects.lights ? scene.lights.size() : 0;
    result.image = s.crop ? Image(s.width, s.height, *s.crop) : Image(s.width, s.height);
    addAovLayers(result.image, s, lights);
    if (!s.deep) return;
    result.deep = DeepImage(s.width, s.height, s.crop ? *s.crop : PixelRect{0, 0, s.width, s.height});
    result.deep->layers = deepLayerNames(s, lights);
    c.deep = &*result.deep;
    c.deepSamples = s.deepSamples;
    c.deepLayers = RayAovs::DeepLayers{asksFor(s, "emission"), asksFor(s, "scatter"), asksFor(s, "scatter") && lights > 1};
}

/// The medium's terms: extinction per value, albedo, constants, and the tables of the
/// transfer function, the emission and 1 - zeta.
void
mediumOf(KernelContext& c, Tables& tables, const VolumeScene& scene, const RenderSettings& s, const EffectSet& effects)
{
    const Medium& m = scene.medium;
    const DensityVolume& volume = scene.density;
    c.field = effects.emission ? &scene.field->grid() : nullptr;
    c.fieldIsDensity = c.field && scene.fieldIsDensity;
    c.color = effects.tint ? scene.color.get() : nullptr;
    c.sigmaPerValue = (m.sigmaA + m.sigmaS) * m.densityScale;
    c.backgroundDensity = volume.grid().background();
    c.constant.source = m.source;
    c.albedo = safeRatio(m.sigmaS, m.sigmaA + m.sigmaS);
    c.constant.ambient = c.albedo * scene.ambient;
    c.anisotropy = m.anisotropy;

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
        c.densityEmitsLinearly = scene.fieldIsDensity && scene.fieldRole == VolumeScene::FieldRole::Emission;
        c.emissionPerDensity = m.emissionColor * m.emissionScale;
        c.backgroundEmission = tables.emission(scene.field->grid().background());
    }
    if (s.zeta == ZetaMode::Table) {
        const double maxValue = effects.transfer ? 1.0 : std::max(0.0, densityHi);
        tables.optics = std::make_unique<OpticalTable>(maxSigma * c.dt * maxValue, s.tableSize);
        c.zeta = TableZeta{tables.optics.get()};
    }
}

/// The lights in index space, the shadow step and the depth past which a light is blocked.
void
lightsOf(KernelContext& c, const VolumeScene& scene, const RenderSettings& s)
{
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
    c.shadowDt = s.shadowStepVoxels * scene.density.minVoxelSize();
    // Past this density integral every channel's transmittance is below minTransmittance.
    double sigmaMin = std::numeric_limits<double>::infinity();
    for (int ch = 0; ch < 3; ++ch) {
        if (c.sigmaPerValue[ch] > 0.0) sigmaMin = std::min(sigmaMin, c.sigmaPerValue[ch]);
    }
    c.shadowStopDepth = s.minTransmittance > 0.0 ? -std::log(s.minTransmittance) / sigmaMin
                                                 : std::numeric_limits<double>::infinity();
}

/// The voxel access: the skip structure and the leaf bricks, or the dense copies; and the
/// shadow caches of directional lights in cache mode. Checks the token between phases: each
/// takes at most about a second.
void
voxelsOf(KernelContext& c, FrameResources& r, const VolumeScene& scene, const RenderSettings& s,
         const EffectSet& effects, const RenderControl& control)
{
    const openvdb::FloatGrid& density = scene.density.grid();
    std::vector<const openvdb::FloatGrid*> spanGrids{&density};
    if (c.field && !c.fieldIsDensity) spanGrids.push_back(c.field);
    const bool cached = effects.lights && s.shadows == ShadowMode::Cache;
    const bool mapped = effects.lights && s.shadows == ShadowMode::Map;
    control.check();
    if (!s.dense || cached || mapped) {
        r.topology = std::make_unique<SpanTopology>(spanGrids, s.sampler, c.motionReach);
    }
    control.check();
    if (s.dense) {
        // The voxels the samplers can read inside the support box, plus their stencil reach.
        openvdb::CoordBBox box = scene.valueVoxels();
        box.expand(filterRadius(s.sampler) + 1);
        r.denseDensity = std::make_unique<DenseGrid>(density, box);
        if (c.field && !c.fieldIsDensity) r.denseField = std::make_unique<DenseGrid>(*c.field, box);
        c.denseDensity = r.denseDensity.get();
        c.denseField = c.fieldIsDensity ? c.denseDensity : r.denseField.get();
    } else {
        c.topology = r.topology.get();
        // The sparse path's stencils; the dense path (and its shadow caches) read the copies.
        r.densityBricks = std::make_unique<LeafBricks>(density.tree(), &r.topology->mask().tree());
        control.check();
        if (c.field && !c.fieldIsDensity) {
            r.fieldBricks = std::make_unique<LeafBricks>(c.field->tree(), &r.topology->mask().tree());
        }
        c.densityBricks = r.densityBricks.get();
        c.fieldBricks = c.fieldIsDensity ? c.densityBricks : r.fieldBricks.get();
        // Lights meet a non-zero background: the gaps' in-scattering varies, so walk them.
        c.wholeRays = effects.lights && c.backgroundDensity != 0.0;
    }
    if ((!cached && !mapped) || r.topology->empty()) return;
    if (mapped && c.backgroundDensity != 0.0) {
        // Why refuse: the sweep takes the density outside the mask's blocks to be zero.
        throw InputError("--shadows map: grid '" + density.getName() +
                         "' has a non-zero background density; use --shadows exact");
    }
    for (IndexLight& l : c.lights) {
        if (!l.directional) continue;
        l.cache = int(c.shadowCaches.size());
        if (cached) {
            r.caches.push_back(makeShadowCache(*r.topology));
            c.shadowCaches.push_back(r.caches.back().get());
            c.shadowMaps.push_back(nullptr);
        } else {
            // The map's nodes as far apart as the primary samples that read it across the
            // light, and a shadow step apart along it: a lookup is then the shadow march's
            // midpoint rule at its own step, with only the blend across the light added.
            control.check();
            const double perWorld = l.toLightIndex.length();
            const double across = c.dt * perWorld, along = c.shadowDt * perWorld;
            r.maps.push_back(makeShadowMap(*r.topology, l.toLightIndex, across, along));
            c.shadowCaches.push_back(nullptr);
            c.shadowMaps.push_back(r.maps.back().get());
        }
    }
}

/// What the side structures of @a r hold now (the bricks: those the rays filled).
void
sideMemoryOf(RenderStats& stats, const FrameResources& r)
{
    if (r.topology) stats.maskBytes = r.topology->memoryBytes();
    for (const auto* bricks : {r.densityBricks.get(), r.fieldBricks.get()}) {
        if (!bricks) continue;
        stats.brickBytes += bricks->memoryBytes();
        stats.bricksFilled += bricks->filledCount();
        stats.bricksIndexed += bricks->brickCount();
    }
    for (const auto* dense : {r.denseDensity.get(), r.denseField.get()}) {
        if (dense) stats.denseBytes += dense->voxelCount() * sizeof(float);
    }
    for (const auto& cache : r.caches) stats.shadowCacheBytes += cache->blockCount() * LazyVoxelCache::kBlockVoxels * sizeof(float);
    for (const auto& map : r.maps) stats.shadowMapBytes += map->memoryBytes();
    if (r.majorants) stats.majorantBytes = r.majorants->memoryBytes();
}

/// The kernel of the effect set, run over every pixel.
RenderStats
runKernel(const KernelContext& c, const EffectSet& effects, const VolumeScene& scene, const RenderSettings& s)
{
    // A deep image and a moving medium take the kernels with AOVs: they record each ray's
    // steps, and give each ray its time.
    const bool aovs = !s.aovs.empty() || s.deep || c.velocity;
    if (s.integrator == Integrator::Path) return runPathTracing(c, effects, scatters(scene));
    if (effects.transfer) return runTransferFunction(c, aovs);
    if (effects.lights) return runSingleScattering(c, effects);
    return runEmissionAbsorption(c, effects, s.quadrature, aovs);
}

/// The EXR attributes of a zeta-model image: every setting that shaped it.
std::vector<std::pair<std::string, std::string>>
metadataOf(const VolumeScene& scene, const RenderSettings& s, const KernelContext& c, const RenderResult& result,
           const EffectSet& effects)
{
    const Medium& m = scene.medium;
    std::vector<std::pair<std::string, std::string>> md{
        {"zeta:grid", scene.density.label()},
        {"zeta:effects", result.stats.effects},
        {"zeta:sampler", std::string(nameOf(s.sampler))},
        {"zeta:quadrature", std::string(nameOf(s.quadrature))},
        {"zeta:offset", s.jitter ? "jittered, seed " + str(s.seed) : str(s.offset)},
        {"zeta:zeta", std::string(nameOf(s.zeta)) + (s.zeta == ZetaMode::Table ? " " + str(s.tableSize) : "")},
        {"zeta:step", str(s.stepVoxels) + " voxels = " + str(c.dt) + " world units"},
        {"zeta:absorption", str(m.sigmaA)},
        {"zeta:scattering", str(m.sigmaS)},
        {"zeta:source", str(m.source)},
        {"zeta:background", str(s.background)},
        {"zeta:minTransmittance", str(s.minTransmittance)},
        {"zeta:path", s.dense ? "dense" : "sparse"},
        {"zeta:camera", result.camera.describe()}};
    if (s.camera.clipNear > 0.0 || std::isfinite(s.camera.clipFar)) {
        md.emplace_back("zeta:clip", str(s.camera.clipNear) + "," + str(s.camera.clipFar) + " along the view axis");
    }
    if (s.deep) md.emplace_back("zeta:deepSamples", str(s.deepSamples));
    for (auto& entry : integratorMetadata(s)) md.push_back(std::move(entry));
    if (c.velocity) {
        md.emplace_back("zeta:motionBlur", "shutter " + str(s.motion.open) + "," + str(s.motion.close) + " frames at " +
                                               str(s.motion.fps) + " fps, " + str(s.motion.samples) +
                                               " rays a pixel, velocity '" + scene.velocity->getName() + "'");
    }
    if (effects.lights) {
        md.emplace_back("zeta:shadows", std::string(nameOf(s.shadows)) + ", step " + str(s.shadowStepVoxels) + " voxels");
    }
    return md;
}

/// render(), inside the task arena of the settings' thread count: the kernel context built
/// part by part, then the kernel.
RenderResult
renderInArena(const VolumeScene& scene, const RenderSettings& s, const RenderControl& control, int threads)
{
    scene.validate();
    const EffectSet effects = scene.effects();
    checkRuleFits(s, effects);
    checkDeepFits(s, effects, scene);
    checkMotionFits(s);
    checkIntegratorFits(s, effects, scene);
    // Refuse what would need more memory or time than sensible before allocating any of it.
    Image probe;  // 0 pixels: counts the AOV channels only
    addAovLayers(probe, s, effects.lights ? scene.lights.size() : 0);
    const RenderBudget budget = estimateBudget(scene, s, probe.layers.size());
    checkBudget(budget, s, machineMemoryBytes());
    control.note(largeRenderNote(budget, machineMemoryBytes()));

    RenderResult result;
    KernelContext c;
    FrameResources resources;
    frameOf(c, result, scene, s, effects, control);
    const auto tSetup = Clock::now();
    mediumOf(c, resources.tables, scene, s, effects);
    if (effects.lights) lightsOf(c, scene, s);
    voxelsOf(c, resources, scene, s, effects, control);
    if (s.integrator == Integrator::Path) resources.majorants = makeMajorants(c, scene);
    if (resources.topology) resources.topology->dropMask();
    const double setupSeconds = secondsSince(tSetup);
    control.check();
    imageOf(c, result, scene, s, effects);

    const auto t0 = Clock::now();
    result.stats = runKernel(c, effects, scene, s);
    result.stats.seconds = secondsSince(t0);
    control.check();  // the kernel skipped its remaining tiles: the image is incomplete
    result.stats.setupSeconds = setupSeconds;
    result.stats.threads = threads;
    sideMemoryOf(result.stats, resources);
    result.stats.effects = s.integrator == Integrator::Path ? pathEffects(effects.describe(scene), scene, s)
                                                            : effects.describe(scene);
    result.image.metadata = metadataOf(scene, s, c, result, effects);
    result.image.camera = c.camera.exrCamera();
    if (result.deep) {
        result.deep->metadata = result.image.metadata;
        result.deep->camera = result.image.camera;
    }
    return result;
}

} // namespace

RenderResult
render(const VolumeScene& scene, const RenderSettings& s, const RenderControl& control)
{
    validate(s);
    return runInArena(s.threads, [&](int threads) { return renderInArena(scene, s, control, threads); });
}

} // namespace zeta
