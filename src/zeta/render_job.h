#pragma once
/// @file render_job.h
/// @brief A render job, every option of `zeta render` as plain data, and rendering it from
/// .vdb files or from grids already in memory, with progress and cancellation.
///
/// Spaces and units: positions, directions and lengths in a job's Scene are world space;
/// steps are in voxels (of the density grid's shortest edge); images are pixels with row 0
/// at the top, RGB associated (premultiplied) and linear.

#include "core/error.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/render_control.h"
#include "render/render_stats.h"
#include "render/vdb_render_model.h"
#include "render/volume_scene.h"
#include "scene/scene.h"
#include "vdb/voxel_validation.h"

#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// Which optical model renders a job.
enum class Model {
    Zeta,       ///< zeta's own: the job's scene (medium, lights, transfer function, settings)
    VdbRender,  ///< OpenVDB vdb_render's model and camera: job.vdbRender, on the scene's density grid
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

/// @brief A finished render.
struct RenderOutput {
    /// RGBA and the AOV layers as float arrays (Image::layers: "transmittance.R", ...,
    /// "error"); a crop holds only its window.
    Image image;
    RenderStats stats;
    std::string label;              ///< the density grid: "file.vdb:name", or the in-memory grid's name
    std::optional<Camera> camera;   ///< Model::Zeta: the resolved camera
    std::optional<ErrorSummary> error;
    std::vector<std::string> warnings;  ///< sanitized voxels, a reference that did not converge, a tolerance not met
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

/// @brief Refuse, before any work, outputs that are not .exr or .png, name AOVs for a PNG,
/// would overwrite one of @a inputs, or cannot be written. @throw InputError naming the output.
void checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs);

/// @brief Write @a output's image to every one of @a outputs, each atomically: an EXR with
/// the AOV layers its Output names (and "error" when estimated), a crop as its data window
/// inside the full display window; a PNG holds RGBA only. @throw InputError naming the file.
void writeOutputs(const RenderOutput& output, const std::vector<Output>& outputs);

} // namespace zeta
