#include "zeta/render_job.h"

#include "core/error.h"
#include "core/file_name.h"
#include "core/format.h"
#include "render/error_estimate.h"
#include "render/image_io.h"
#include "render/reference.h"
#include "render/renderer.h"
#include "render/atomic_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace zeta {

namespace {

void
noteSanitized(const DensityVolume& volume, std::vector<std::string>& warnings)
{
    if (volume.badVoxels().total() > 0 || volume.badVoxels().badBackground) {
        warnings.push_back(volume.label() + ": " + volume.badVoxels().describe() + " rendered as 0 (--sanitize)");
    }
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
    const RenderSettings& settings = job.scene.settings;
    const Accuracy& a = job.accuracy;
    if (a.tolerance && !(*a.tolerance > 0.0)) throw InputError("--tolerance " + str(*a.tolerance) + ": must be > 0");
    if (a.reference && (a.estimateError || a.tolerance)) {
        throw InputError("--reference is converged already: it takes neither --estimate-error nor --tolerance");
    }
    RenderOutput out;
    out.label = volume.density.label();
    noteSanitized(volume.density, out.warnings);
    if (volume.field) noteSanitized(*volume.field, out.warnings);

    RenderResult result;
    if (a.tolerance || a.estimateError) {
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
        if (!ref.converged) {
            out.warnings.push_back("the reference did not converge: halving the step to " + str(ref.stepVoxels) +
                                   " voxels still changed a pixel by " + str(ref.lastChange));
        }
        result = std::move(ref.render);
    } else {
        result = render(volume, settings, control);
    }
    out.image = std::move(result.image);
    out.stats = result.stats;
    out.camera = result.camera;
    return out;
}

/// vdb_render's model on @a volume's density grid.
RenderOutput
renderVdbRender(const DensityVolume& volume, const RenderJob& job, const RenderControl& control)
{
    RenderOutput out;
    out.label = volume.label();
    noteSanitized(volume, out.warnings);
    out.image = renderVdbRenderModel(volume.grid(), job.vdbRender, &out.stats, control);
    out.stats.effects = std::string("vdb_render model: absorption, single scattering (1 directional light, ") +
                        (job.vdbRender.shadowCache ? "shadow cache)" : "exact shadows)");
    return out;
}

BadVoxelPolicy
policyOf(const VolumeBinding& b)
{
    return b.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse;
}

/// The grids @a job's scene binds; with a scene file, a problem names the file and the JSON
/// path that led to it (volume.file for a missing volume file, else volume).
VolumeScene
loadVolume(const RenderJob& job)
{
    if (job.sceneFile.empty()) return VolumeScene::load(job.scene);
    try {
        return VolumeScene::load(job.scene);
    } catch (const InputError& e) {
        const bool noFile = !std::filesystem::is_regular_file(job.scene.volume.file);
        throw InputError(job.sceneFile + (noFile ? ": volume.file: " : ": volume: ") + e.what());
    }
}

/// The image with only the AOV layers @a aovs (and the error estimate) kept.
Image
withLayers(const Image& image, const std::vector<std::string>& aovs)
{
    Image out = image;
    out.layers.clear();
    for (const auto& layer : image.layers) {
        const std::string& name = layer.first;
        bool keep = name == "error";
        for (const std::string& aov : aovs) {
            keep = keep || name.rfind(aov + ".", 0) == 0 || name.rfind(aov + "_", 0) == 0;
        }
        if (keep) out.layers.push_back(layer);
    }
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
    const VolumeBinding& b = job.scene.volume;
    if (job.model == Model::VdbRender) {
        validate(job.vdbRender);
        return renderVdbRender(DensityVolume::load(b.file, b.density, policyOf(b), b.fromLevelSet), job, control);
    }
    validate(job.scene.settings);
    return renderZeta(loadVolume(job), job, control);
}

RenderOutput
render(const VolumeGrids& grids, const RenderJob& job, const RenderControl& control)
{
    const VolumeBinding& b = job.scene.volume;
    if (job.model == Model::VdbRender) {
        validate(job.vdbRender);
        if (!grids.density) throw InputError("in-memory grids: no density grid given");
        if (grids.emission || grids.temperature || grids.color) {
            throw InputError("--model vdb_render renders a density grid alone: no emission, temperature or colour");
        }
        const std::string name = grids.density->getName();
        return renderVdbRender(DensityVolume::fromGrid(grids.density, name.empty() ? "in-memory density grid" : name,
                                                       policyOf(b), b.fromLevelSet),
                               job, control);
    }
    validate(job.scene.settings);
    return renderZeta(VolumeScene::fromGrids(job.scene, grids), job, control);
}

void
checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs)
{
    for (const Output& out : outputs) {
        const bool exr = hasExtension(out.path, ".exr");
        if (!exr && !hasExtension(out.path, ".png")) {
            throw InputError("-o " + out.path + ": the output must end in .exr or .png");
        }
        if (!exr && !out.aovs.empty()) throw InputError("--aov: " + out.path + " is a PNG, which holds RGBA only");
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
        if (hasExtension(out.path, ".exr")) {
            writeExr(withLayers(output.image, out.aovs), out.path);
        } else {
            writePng(output.image, out.path);
        }
    }
}

} // namespace zeta
