#pragma once
/// @file render_job.h
/// @brief A render job, every option of `zeta render` as plain data, and rendering it from
/// .vdb files or from grids already in memory, with progress and cancellation.
///
/// Spaces and units: positions, directions and lengths in a job's Scene are world space;
/// steps are in voxels (of the density grid's shortest edge); images are pixels with row 0
/// at the top, RGB associated (premultiplied) and linear.

#include "zeta/camera.h"
#include "zeta/control.h"
#include "zeta/deep_image.h"
#include "zeta/error.h"
#include "zeta/image.h"
#include "zeta/options.h"
#include "zeta/scene.h"
#include "zeta/stats.h"
#include "zeta/vdb_render.h"

#include <openvdb/openvdb.h>

#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief Grids already in memory standing in for a VolumeBinding's file and selectors.
/// @details All must share the density grid's index space (the same transform); they are
/// shared, not copied, except where a conversion (double to float, level set to fog,
/// sanitizing, a binding's transform) needs a copy. The caller's grids are never modified.
struct VolumeGrids {
    openvdb::GridBase::Ptr density;      ///< scalar (float or double) grid; required
    openvdb::GridBase::Ptr emission;     ///< scalar grid: emission, as VolumeBinding::emission
    openvdb::GridBase::Ptr temperature;  ///< scalar grid: through the medium's blackbody mapping
    openvdb::GridBase::Ptr color;        ///< vec3 grid: the medium's colour, as VolumeBinding::color
    openvdb::GridBase::Ptr velocity;     ///< vec3 grid: world units per second, for motion blur
};

/// @brief How a zeta-model job treats the error of its step (the CLI's --reference,
/// --estimate-error, --tolerance; at most one of them).
struct Accuracy {
    bool reference = false;           ///< render the converged reference instead
    bool estimateError = false;       ///< also render at half the step: an "error" layer and its summary
    std::optional<double> tolerance;  ///< choose the step whose estimated max error is at most this
};

/// @brief Every option of `zeta render`, with the CLI's defaults.
struct RenderJob {
    /// The volume binding (file and grids), medium, lights, camera and settings; outputs are
    /// what writeOutputs() writes. Defaults: the CLI's emission-absorption model (absorption
    /// 1, source 1).
    Scene scene = emissionAbsorptionScene();
    Model model = Model::Zeta;
    VdbRenderSettings vdbRender;  ///< Model::VdbRender: vdb_render's defaults (1920x1080, step 1, ...)
    Accuracy accuracy;            ///< Model::Zeta only
    /// The scene file the job was read from, if any: a volume that fails to load is then
    /// reported with it and the key that led there ("shot.json: volume.file: ...").
    std::string sceneFile;

    /// The scene of `zeta render FILE` without a scene file: absorption 1 per unit density
    /// per world unit, constant source 1, no lights.
    static Scene emissionAbsorptionScene();
};

/// What --estimate-error and --tolerance found.
struct ErrorSummary {
    double maxError = 0.0, rmsError = 0.0;  ///< over the image's pixels, max over RGBA
    double stepVoxels = 0.0;                ///< the step rendered
    int order = 0;                          ///< the rule's observed order
    int renders = 0;                        ///< renders it took
};

/// What --reference converged to.
struct ReferenceSummary {
    double stepVoxels = 0.0;  ///< the step it ended at (0 for the step-free exact rule)
    double lastChange = 0.0;  ///< max per-channel change of its last halving of the step
    bool converged = false;   ///< lastChange within the reference's tolerance (1e-7)
};

/// @brief A finished render.
struct RenderOutput {
    /// RGBA and the AOV layers as float arrays (Image::layers: "transmittance.R", ...,
    /// "error"); a crop holds only its window.
    Image image;
    /// The deep image, when the job's outputs (or its settings) ask for one: its window and
    /// metadata the image's.
    std::optional<DeepImage> deep;
    RenderStats stats;
    std::string label;              ///< the density grid: "file.vdb:name", or the in-memory grid's name
    std::optional<Camera> camera;   ///< Model::Zeta: the resolved camera
    std::optional<ErrorSummary> error;
    std::optional<ReferenceSummary> reference;  ///< Accuracy::reference
    /// Wall time of the whole render() call, seconds: loading, every render an accuracy mode
    /// took (stats hold the last one's), and setup.
    double seconds = 0.0;
    /// Said once each, in one line: sanitized voxels, a reference that did not converge, a
    /// tolerance not met, an empty image and why, ignored options, fewer threads than asked.
    std::vector<std::string> warnings;
};

/// @brief Render @a job from the file its scene binds (job.scene.volume.file).
/// @details Runs in a TBB task_arena of the settings' thread count (0: all cores), setup
/// included. @a control's progress is called from worker threads; its token stops the render
/// within about an image tile's work.
/// @throw InputError naming the file, grid, option or scene key for bad input;
///        RenderCancelled when cancelled.
RenderOutput render(const RenderJob& job, const RenderControl& control = {});

/// @brief Render @a job from grids already in memory (no file is read): job.scene.volume's
/// file and grid selectors are ignored, its fromLevelSet, sanitize and transform apply.
/// The grids are shared, never modified. @throw as render(job).
RenderOutput render(const VolumeGrids& grids, const RenderJob& job, const RenderControl& control = {});

/// @brief Refuse, before any file is read, a job whose settings (those of its model) or
/// accuracy modes are impossible: the checks render() makes first, for front ends that want
/// them before anything else. @throw InputError naming the option.
void validate(const RenderJob& job);

/// @brief Refuse, before any work, outputs that are not .exr or .png, name AOVs for a PNG,
/// ask a deep image of a PNG or in a format deep files lack (half, a codec but none or zips),
/// would overwrite one of @a inputs, or cannot be written. @throw InputError naming the output.
void checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs);

/// @brief Write @a output's image to every one of @a outputs, each atomically: an EXR with
/// the AOV layers its Output names (and "error" when estimated), a crop as its data window
/// inside the full display window; a PNG holds RGBA only; a deep output the deep image, with
/// the AOV layers it names that split the colour. @throw InputError naming the file.
void writeOutputs(const RenderOutput& output, const std::vector<Output>& outputs);

} // namespace zeta
