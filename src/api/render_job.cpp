#include "zeta/render_job.h"

#include "accuracy/error_estimate.h"
#include "accuracy/reference.h"
#include "api/loaded_render.h"
#include "core/format.h"
#include "render/renderer.h"
#include "vdb_render/vdb_render_model.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/image_io.h"
#include "zeta/limits.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>

namespace zeta {

namespace {

/// Says in one line that the machine ran fewer threads than --threads asked for.
void
noteThreads(int requested, const RenderStats& stats, std::vector<std::string>& warnings)
{
    if (requested > stats.threads && stats.threads > 0) {
        warnings.push_back("--threads " + str(requested) + ": this machine runs " + str(stats.threads) +
                           " threads at once; rendered on " + str(stats.threads));
    }
}

/// Whether no pixel of @a image has any opacity or colour.
bool
emptyImage(const Image& image)
{
    return std::all_of(image.rgba.begin(), image.rgba.end(), [](float v) { return v == 0.0f; });
}

/// Says why an image came out empty, when the reason is the input's: never a silent black frame.
void
noteEmpty(const DensityVolume& volume, const openvdb::Vec3d& sigmaPerDensity, bool emits, const RenderOutput& out,
          std::vector<std::string>& warnings)
{
    if (!emptyImage(out.image)) return;
    const std::string what = "the image is empty: ";
    if (volume.valueVoxels().empty()) {
        warnings.push_back(what + volume.label() + " has no active voxels");
    } else if (out.stats.rays > 0 && out.stats.raysHit == 0) {
        warnings.push_back(what + "the camera misses the volume (no ray enters its box)");
    } else if (volume.maxValue() <= 0.0f) {
        warnings.push_back(what + volume.label() + " holds no density above 0");
    } else if (sigmaPerDensity == openvdb::Vec3d(0.0) && !emits) {
        warnings.push_back(what + "the extinction is 0 (density scale 0, or no absorption or scattering)");
    }
}

/// The EXR attributes of a vdb_render-model image: every setting that shaped it.
std::vector<std::pair<std::string, std::string>>
vdbRenderMetadata(const DensityVolume& volume, const VdbRenderSettings& s, const RenderStats& stats)
{
    std::string camera = std::string(nameOf(s.camera)) + " translate=" + str(s.translate);
    if (s.rotate) camera += " rotate=" + str(*s.rotate);
    if (s.lookat) camera += " lookat=" + str(*s.lookat) + " up=" + str(s.up);
    if (s.camera == VdbRenderCamera::Perspective) {
        camera += s.fov ? " fov=" + str(*s.fov) : " focal=" + str(s.focal);
        camera += " aperture=" + str(s.aperture);
    } else {
        camera += " frame=" + str(s.frame);
    }
    camera += " near=" + str(s.nearPlane) + " far=" + str(s.farPlane);
    return {{"zeta:grid", volume.label()},
            {"zeta:model", std::string(nameOf(Model::VdbRender))},
            {"zeta:effects", stats.effects},
            {"zeta:absorb", str(s.absorb)},
            {"zeta:scatter", str(s.scatter)},
            {"zeta:light", str(s.lightDir) + " colour " + str(s.lightColor)},
            {"zeta:gain", str(s.gain)},
            {"zeta:cutoff", str(s.cutoff)},
            {"zeta:step", str(s.step) + " voxels"},
            {"zeta:shadowstep", str(s.shadowStep) + " voxels"},
            {"zeta:shadows", s.shadowCache ? "cache, spacing " + str(s.shadowCacheSpacing) + " voxels" : "exact"},
            {"zeta:camera", camera}};
}

ErrorSummary
summaryOf(const EstimatedRender& e)
{
    return ErrorSummary{e.maxError, e.rmsError, e.stepVoxels, e.order, e.renders};
}

/// zeta's own model on the loaded @a volume, with the job's accuracy mode.
RenderOutput
renderZeta(const VolumeScene& volume, const RenderJob& job, const RenderControl& control)
{
    RenderSettings settings = job.scene.settings;
    settings.deep = settings.deep || std::any_of(job.scene.outputs.begin(), job.scene.outputs.end(),
                                                 [](const Output& o) { return o.deep; });
    const Accuracy& a = job.accuracy;
    RenderOutput out;
    out.label = volume.density.label();
    noteLoading(volume.density, out.warnings);
    if (volume.field) noteLoading(*volume.field, out.warnings);

    RenderResult result;
    if (settings.integrator == Integrator::Path) {
        // A path-traced pixel meets the tolerance by its own samples' standard error.
        if (a.tolerance) settings.path.tolerance = *a.tolerance;
        result = render(volume, settings, control);
        if (result.stats.pixelsAboveTolerance > 0) {
            out.warnings.push_back("--tolerance " + str(*a.tolerance) + " not met: " + str(result.stats.pixelsAboveTolerance) +
                                   " pixels reached " + str(kMaxPathSamples) + " paths above it");
        }
    } else if (a.tolerance || a.estimateError) {
        EstimatedRender e = a.tolerance ? renderToTolerance(volume, settings, *a.tolerance, control)
                                        : renderWithErrorEstimate(volume, settings, control);
        out.error = summaryOf(e);
        if (a.tolerance && e.maxError > *a.tolerance) {
            out.warnings.push_back("--tolerance " + str(*a.tolerance) + " not met: estimated max error " +
                                   str(e.maxError) + " at step " + str(e.stepVoxels) + " voxels");
        }
        result = std::move(e.render);
    } else if (a.reference) {
        ReferenceResult ref = renderReference(volume, settings, control);
        out.reference = ReferenceSummary{ref.stepVoxels, ref.lastChange, ref.converged};
        if (!ref.converged) {
            out.warnings.push_back("the reference did not converge: halving the step to " + str(ref.stepVoxels) +
                                   " voxels still changed a pixel by " + str(ref.lastChange));
        }
        result = std::move(ref.render);
    } else {
        result = render(volume, settings, control);
    }
    out.image = std::move(result.image);
    out.deep = std::move(result.deep);
    out.stats = result.stats;
    out.camera = result.camera;
    noteThreads(settings.threads, out.stats, out.warnings);
    const Medium& m = volume.medium;
    // Only grids emit where nothing absorbs; a constant source shines through its extinction.
    const bool emits = volume.field || volume.transferFunction;
    noteEmpty(volume.density, (m.sigmaA + m.sigmaS) * m.densityScale, emits, out, out.warnings);
    if (settings.shadows != ShadowMode::Exact && !volume.effects().lights) {
        out.warnings.push_back("--shadows " + std::string(nameOf(settings.shadows)) +
                               ": the scene has no lights that shine on the medium; nothing to tabulate");
    }
    return out;
}

/// vdb_render's model on @a volume's density grid.
RenderOutput
renderVdbRender(const DensityVolume& volume, const RenderJob& job, const RenderControl& control)
{
    RenderOutput out;
    out.label = volume.label();
    noteLoading(volume, out.warnings);
    out.image = renderVdbRenderModel(volume.grid(), job.vdbRender, &out.stats, control);
    out.stats.effects = std::string("vdb_render model: absorption, single scattering (1 directional light, ") +
                        (job.vdbRender.shadowCache ? "shadow cache)" : "exact shadows)");
    noteThreads(job.vdbRender.threads, out.stats, out.warnings);
    noteEmpty(volume, job.vdbRender.absorb + job.vdbRender.scatter, false, out, out.warnings);
    out.image.metadata = vdbRenderMetadata(volume, job.vdbRender, out.stats);
    return out;
}

BadVoxelPolicy
policyOf(const VolumeBinding& b)
{
    return b.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse;
}

} // namespace

/// With a scene file, a problem names the file and the JSON path that led to it (volume.file
/// for a missing volume file, else volume).
VolumeScene
loadJobVolume(const RenderJob& job)
{
    if (job.sceneFile.empty()) return VolumeScene::load(job.scene);
    try {
        return VolumeScene::load(job.scene);
    } catch (const InputError& e) {
        const bool noFile = !std::filesystem::is_regular_file(job.scene.volume.file);
        throw InputError(job.sceneFile + (noFile ? ": volume.file: " : ": volume: ") + e.what());
    }
}

namespace {

/// Whether layer @a name is one of @a aovs' (or the error estimate).
bool
isLayerOf(const std::string& name, const std::vector<std::string>& aovs)
{
    bool keep = name == "error";
    for (const std::string& aov : aovs) keep = keep || name.rfind(aov + ".", 0) == 0 || name.rfind(aov + "_", 0) == 0;
    return keep;
}

/// The image with only the AOV layers @a aovs (and the error estimate) kept.
Image
withLayers(const Image& image, const std::vector<std::string>& aovs)
{
    Image out = image;
    out.layers.clear();
    for (const auto& layer : image.layers) {
        if (isLayerOf(layer.first, aovs)) out.layers.push_back(layer);
    }
    return out;
}

/// The deep image with only the layers of @a aovs kept.
DeepImage
withDeepLayers(const DeepImage& image, const std::vector<std::string>& aovs)
{
    std::vector<std::size_t> kept;
    for (std::size_t l = 0; l < image.layers.size(); ++l) {
        if (isLayerOf(image.layers[l], aovs)) kept.push_back(l);
    }
    if (kept.size() == image.layers.size()) return image;
    DeepImage out = image;
    out.layers.clear();
    for (const std::size_t l : kept) out.layers.push_back(image.layers[l]);
    const std::size_t stride = image.layers.size();
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        std::vector<float>& values = out.layerValues[p];
        values.clear();
        for (std::size_t k = 0; k < image.pixels[p].size(); ++k) {
            for (const std::size_t l : kept) values.push_back(image.layerValues[p][k * stride + l]);
        }
    }
    return out;
}

/// render(grids, job), untimed.
RenderOutput
renderGrids(const VolumeGrids& grids, const RenderJob& job, const RenderControl& control)
{
    const VolumeBinding& b = job.scene.volume;
    validate(job);
    if (job.model == Model::VdbRender) {
        if (!grids.density) throw InputError("in-memory grids: no density grid given");
        if (grids.emission || grids.temperature || grids.color) {
            throw InputError("--model vdb_render renders a density grid alone: no emission, temperature or colour");
        }
        const std::string name = grids.density->getName();
        return renderVdbRender(DensityVolume::fromGrid(grids.density, name.empty() ? "in-memory density grid" : name,
                                                       policyOf(b), b.fromLevelSet),
                               job, control);
    }
    return renderZeta(VolumeScene::fromGrids(job.scene, grids), job, control);
}

/// @a render() timed whole.
template <typename RenderF>
RenderOutput
timed(RenderF&& render)
{
    const auto t0 = std::chrono::steady_clock::now();
    RenderOutput out = render();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace

Scene
RenderJob::emissionAbsorptionScene()
{
    Scene scene;
    scene.medium.sigmaA = openvdb::Vec3d(1.0);
    scene.medium.sigmaS = openvdb::Vec3d(0.0);
    scene.medium.source = openvdb::Vec3d(1.0);
    return scene;
}

RenderOutput
render(const RenderJob& job, const RenderControl& control)
{
    return timed([&] {
        const VolumeBinding& b = job.scene.volume;
        validate(job);
        if (job.model == Model::VdbRender) {
            return renderVdbRender(DensityVolume::load(b.file, b.density, policyOf(b), b.fromLevelSet), job, control);
        }
        return renderZeta(loadJobVolume(job), job, control);
    });
}

RenderOutput
renderLoaded(const VolumeScene& volume, const RenderJob& job, const RenderControl& control)
{
    return timed([&] {
        validate(job);
        return renderZeta(volume, job, control);
    });
}

RenderOutput
render(const VolumeGrids& grids, const RenderJob& job, const RenderControl& control)
{
    return timed([&] { return renderGrids(grids, job, control); });
}

void
validate(const RenderJob& job)
{
    if (job.model == Model::VdbRender) {
        for (const Output& out : job.scene.outputs) {
            if (out.deep) throw InputError("--deep " + out.path + ": is an option of zeta's own model, not of --model vdb_render");
        }
        return validate(job.vdbRender);
    }
    validate(job.scene.settings);
    const Accuracy& a = job.accuracy;
    if (a.tolerance && !(*a.tolerance > 0.0)) throw InputError("--tolerance " + str(*a.tolerance) + ": must be > 0");
    if (a.reference && (a.estimateError || a.tolerance)) {
        throw InputError("--reference is converged already: it takes neither --estimate-error nor --tolerance");
    }
    if (job.scene.settings.integrator == Integrator::Path && (a.reference || a.estimateError)) {
        throw InputError(std::string(a.reference ? "--reference" : "--estimate-error") +
                         " is the march's step study; --integrator path estimates its error by the variance of its "
                         "samples (--aov variance, --tolerance)");
    }
}

namespace {

/// A deep output: an .exr of float channels, none or zips (zip, the default, meaning zips).
void
checkDeepOutput(const Output& out, bool exr)
{
    const std::string what = "--deep " + out.path + ": ";
    if (!exr) throw InputError(what + "a deep image is an .exr");
    if (out.exr.half) throw InputError(what + "deep samples stay float (their Z and ZBack need it); drop --exr-half");
    const ExrCompression c = out.exr.compression;
    if (c != ExrCompression::None && c != ExrCompression::Zip && c != ExrCompression::Zips) {
        throw InputError(what + "a deep EXR takes --exr-compression none or zips (OpenEXR codes deep data with no "
                                "other), not " + std::string(nameOf(c)));
    }
}

/// The codec a deep output writes: zip, the flat images' default, as zips.
ExrCompression
deepCompressionOf(const Output& out)
{
    return out.exr.compression == ExrCompression::Zip ? ExrCompression::Zips : out.exr.compression;
}

} // namespace

void
checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs)
{
    for (const Output& out : outputs) {
        const bool exr = hasExtension(out.path, ".exr");
        if (!exr && !hasExtension(out.path, ".png")) {
            throw InputError("-o " + out.path + ": the output must end in .exr or .png");
        }
        if (!exr && !out.aovs.empty()) throw InputError("--aov: " + out.path + " is a PNG, which holds RGBA only");
        if (!exr && !(out.exr == ExrFormat{})) {
            throw InputError(out.path + ": a PNG has no EXR format (half channels, compression)");
        }
        if (out.deep) checkDeepOutput(out, exr);
        for (const std::string& input : inputs) {
            std::error_code ec;
            if (std::filesystem::equivalent(out.path, input, ec)) {
                throw InputError("-o " + out.path + ": is the input file");
            }
        }
        checkWritable(out.path);
    }
}

void
writeOutputs(const RenderOutput& output, const std::vector<Output>& outputs)
{
    for (const Output& out : outputs) {
        if (out.deep) {
            if (!output.deep) throw InputError("--deep " + out.path + ": the render made no deep image");
            writeDeepExr(withDeepLayers(*output.deep, out.aovs), out.path, deepCompressionOf(out), output.stats.threads);
        } else if (hasExtension(out.path, ".exr")) {
            writeExr(withLayers(output.image, out.aovs), out.path, output.stats.threads, out.exr);
        } else {
            writePng(output.image, out.path);
        }
    }
}

} // namespace zeta
