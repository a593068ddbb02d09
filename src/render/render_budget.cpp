#include "render/render_budget.h"

#include "core/format.h"
#include "render/deep_pixel.h"
#include "zeta/error.h"

#include <unistd.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace zeta {

namespace {

/// A leaf brick holds 9^3 floats; the span mask adds apron leaves, about half as many again.
constexpr double kBrickBytesPerLeaf = 729.0 * sizeof(float) * 1.5;
/// A shadow cache holds a float per voxel of the mask's leaves.
constexpr double kCacheBytesPerLeaf = 512.0 * sizeof(float) * 1.5;
/// A shadow map holds a float per node over the mask's leaves, its blocks' aprons adding 729/512
/// (shadow_map.h); nodes per voxel are 1 / (step^2 * shadow step).
constexpr double kMapBytesPerLeafVoxelNode = 1.5 * (729.0 / 512.0) * sizeof(float);
/// A deep pixel's two vectors (samples and layer values), before what they hold.
constexpr double kDeepPixelBytes = 2.0 * sizeof(std::vector<float>);

std::string
gib(double bytes)
{
    std::ostringstream os;
    os.precision(3);
    os << bytes / double(1ull << 30) << " GiB";
    return os.str();
}

} // namespace

RenderBudget
estimateBudget(const VolumeScene& scene, const RenderSettings& s, std::size_t layers)
{
    RenderBudget b;
    b.pixels = s.crop ? std::uint64_t(s.crop->width()) * std::uint64_t(s.crop->height())
                      : std::uint64_t(s.width) * std::uint64_t(s.height);
    b.imageBytes = double(b.pixels) * double(4 + layers) * sizeof(float);
    const openvdb::CoordBBox voxels = scene.valueVoxels();
    const double grids = scene.field && !scene.fieldIsDensity ? 2.0 : 1.0;
    if (s.dense && !voxels.empty()) {
        const openvdb::Coord d = voxels.dim();
        b.denseBytes = grids * double(d.x() + 4) * double(d.y() + 4) * double(d.z() + 4) * sizeof(float);
    } else {
        b.brickBytes = grids * double(scene.density.grid().tree().leafCount()) * kBrickBytesPerLeaf;
    }
    // The kernel runs shadow work exactly when the effect set has lights.
    const bool lights = scene.effects().lights;
    if (lights && s.shadows == ShadowMode::Cache) {
        b.cacheBytes = double(scene.lights.size()) * double(scene.density.grid().tree().leafCount()) * kCacheBytesPerLeaf;
    }
    if (lights && s.shadows == ShadowMode::Map) {
        const double nodesPerVoxel = 1.0 / (s.stepVoxels * s.stepVoxels * s.shadowStepVoxels);
        b.mapBytes = double(scene.lights.size()) * double(scene.density.grid().tree().leafCount()) * 512.0 *
                     nodesPerVoxel * kMapBytesPerLeafVoxelNode;
    }
    if (!voxels.empty()) {
        const openvdb::Vec3d d = voxels.dim().asVec3d();
        const double diagonal = d.length();  // voxels
        b.samples = double(b.pixels) * std::ceil(diagonal / s.stepVoxels);
        if (s.motion.enabled) b.samples *= double(s.motion.samples);
        if (s.deep) {
            // A deep pixel holds at most its samples, and at most a sample a step (and its last, shorter one).
            const double perPixel = std::min(double(s.deepSamples), std::ceil(diagonal / s.stepVoxels) + 1.0);
            const double layerBytes = double(deepLayerNames(s, lights ? scene.lights.size() : 0).size()) * sizeof(float);
            b.deepBytes = double(b.pixels) * (kDeepPixelBytes + perPixel * (sizeof(DeepSample) + layerBytes));
        }
        if (lights && s.shadows == ShadowMode::Exact) {
            b.samples *= 1.0 + double(scene.lights.size()) * std::ceil(diagonal / s.shadowStepVoxels);
        }
    }
    return b;
}

std::string
largeRenderNote(const RenderBudget& b, std::uint64_t machineBytes)
{
    // A render past any of these takes minutes or most of the machine: say so before it starts.
    constexpr double kLargeMemoryFraction = 0.25, kLargePixels = 1e8, kLargeSamples = 1e11;
    const double memory = b.bytes() / double(machineBytes);
    if (memory <= kLargeMemoryFraction && double(b.pixels) <= kLargePixels && b.samples <= kLargeSamples) return "";
    std::ostringstream os;
    os.precision(3);
    os << "a large render: " << double(b.pixels) / 1e6 << " M pixels, about " << gib(b.bytes()) << " ("
       << std::fixed << std::setprecision(0) << 100.0 * memory << "% of this machine's memory), up to "
       << std::scientific << std::setprecision(2) << b.samples << " samples";
    return os.str();
}

void
checkBudget(const RenderBudget& b, const RenderSettings& s, std::uint64_t machineBytes)
{
    const std::string res = "--res " + str(s.width) + "x" + str(s.height);
    if (b.pixels > kMaxImagePixels) {
        const std::uint64_t parts = (b.pixels + kMaxImagePixels - 1) / kMaxImagePixels;
        throw InputError(res + ": " + str(double(b.pixels)) + " pixels in one image, over 32768^2; render it as " +
                         "--tile I/" + str(parts) + " parts (or more) and zeta merge them");
    }
    if (b.bytes() > double(machineBytes)) {
        std::string why = "needs about " + gib(b.bytes()) + " (image " + gib(b.imageBytes);
        if (b.denseBytes > 0.0) why += ", dense copy " + gib(b.denseBytes);
        if (b.brickBytes > 0.0) why += ", leaf bricks " + gib(b.brickBytes);
        if (b.cacheBytes > 0.0) why += ", shadow caches " + gib(b.cacheBytes);
        if (b.mapBytes > 0.0) why += ", shadow maps " + gib(b.mapBytes);
        if (b.deepBytes > 0.0) why += ", deep image " + gib(b.deepBytes);
        why += ") but this machine has " + gib(double(machineBytes));
        std::string fit;
        if (b.denseBytes > 0.5 * double(machineBytes)) fit = "; drop --dense (the sparse path stores the leaves only)";
        else if (b.imageBytes > 0.5 * double(machineBytes)) fit = "; render it as --tile parts and zeta merge them";
        else if (b.deepBytes > 0.5 * double(machineBytes)) fit = "; use fewer --deep-samples, or --tile parts";
        else if (b.cacheBytes > 0.0) fit = "; use --shadows exact";
        else if (b.mapBytes > 0.0) fit = "; use a coarser --step or --shadows exact";
        throw InputError(res + (s.dense ? " --dense" : "") + ": " + why + fit);
    }
    if (b.samples > kMaxRenderSamples) {
        const double factor = b.samples / kMaxRenderSamples;
        throw InputError("--step " + str(s.stepVoxels) + " --shadow-step " + str(s.shadowStepVoxels) + " " + res +
                         ": up to " + str(b.samples) + " samples, over the " + str(kMaxRenderSamples) +
                         " (about a thousand core-hours) zeta accepts; steps about " + str(std::ceil(factor)) +
                         " times larger, or fewer pixels, would fit");
    }
}

std::uint64_t
machineMemoryBytes()
{
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? std::uint64_t(pages) * std::uint64_t(size) : ~std::uint64_t(0);
}

} // namespace zeta
