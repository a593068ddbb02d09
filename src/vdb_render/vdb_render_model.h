#pragma once
/// @file vdb_render_model.h
/// @brief vdb_render's optical model and camera, in index space like vdb_render.
///
/// A faithful model of OpenVDB 10's `vdb_render` on a fog volume
/// (`tools::VolumeRender<VolumeRayIntersector<FloatGrid>>` configured as vdb_render's
/// main.cc does), so that one scene can be rendered by both and compared. Quirks included.
///
/// Reproduced, with every time and step in index units (voxels of the uniform grid):
/// - The camera: OpenVDB's own PerspectiveCamera / OrthographicCamera, rotated X, Y, Z in
///   degrees then translated; `lookat` aims it with math::aim; with neither `rotate` nor
///   `lookat` it looks at the centre of the active-voxel index bbox mapped to world. Focal
///   length, aperture, frame width, near and far are rounded to float, as vdb_render keeps
///   them; `fov` (horizontal, degrees) becomes a focal length through the aperture.
///   Near and far are planar depths. One ray per pixel centre.
/// - Spans: VolumeRayIntersector with dilation 0 (leaf / active-tile granular, clipped to the
///   node-granular bbox), primary and shadow alike. Shadow rays take the intersector's bbox
///   clip and its leaf-level DDA, but test a bitmap of the leaf blocks (LeafOccupancy)
///   instead of probing the tree at every level.
/// - Primary lattice: t = step·ceil(t0/step), t += step, up to and including t1, measured from
///   the eye along the index ray, restarted in every span.
/// - Density: trilinear (BoxSampler), as float. A sample with density < cutoff is dropped.
/// - Per sample: dT = exp(−(σa+σs)·ρ·step) per channel (a full step, even at span ends);
///   shadow transmittance toward the light with its own lattice (shadowStep) from the
///   sample, each shadow factor exp(−(σa+σs)·ρ·shadowStep / (1 + t·gain)), the shadow ray
///   stopped once |T_shadow|² < cutoff; L += lightColor·σs/(σa+σs)·T_shadow·T·(1 − dT);
///   T *= dT; the primary ray stopped once |T|² < cutoff (squared RGB norm, so alpha stays
///   below 1 in opaque media).
/// - A sample whose shadow ray misses the intersector's bbox (its eye on the face the light
///   leaves through) is dropped entirely, luminance and transmittance alike.
/// - Pixel: RGB = L (associated), alpha = 1 − mean(T); pixels whose ray misses the bbox are
///   0,0,0,0.
///
/// Faster than vdb_render by structure, not by other arithmetic: stencils from padded leaf
/// bricks (LeafBricks) with BoxSampler's own interpolation, one exp per factor when the
/// extinction is grey (the same argument in every channel), the leaf bitmap for shadow spans
/// (empty 128^3 and 32^3 regions passed over whole), and shadow rays that end past the last block of
/// their column along the light (LightColumns) instead of at the bbox.
/// With grey extinction the shadow rays of a row's lit samples run in SIMD lanes, 8 consecutive
/// samples' rays side by side, and the primary densities 8 to an iteration
/// (VdbRenderSettings::simd; vdb_render_tracer.h): the same sums in the same order.
///
/// Differs from vdb_render:
/// - Samples are taken at the index-ray position itself; vdb_render maps it to world and
///   back (getWorldPos, then wsSample), and starts the shadow ray at that round-tripped
///   point. The positions differ by floating-point rounding only (in double; pixels are
///   float), and so do the shadow spans' ends (one DDA per ray instead of one per internal
///   node), so the images agree to rounding; a density or transmittance sitting exactly on
///   a cutoff, or a shadow sample exactly on a span end, could still fall the other way.
/// - Bad input is refused (InputError) instead of rendered: vdb_render silently keeps the
///   unaimed camera when `lookat` is degenerate, gives NaN where σa + σs = 0, and loops
///   forever for a zero step. An empty grid renders transparent; vdb_render refuses it.
/// - A light direction given without a colour uses 0.7,0.7,0.7 (the CLI; vdb_render reads
///   past the end of its option vector there).
/// - Optionally (VdbRenderSettings::shadowCache), shadows from a per-voxel cache of those
///   shadow rays instead of one per sample: not vdb_render's, and only as close as the
///   trilinear blend of the eight voxels' shadow depths.

#include "zeta/control.h"
#include "zeta/image.h"
#include "zeta/stats.h"
#include "zeta/vdb_render.h"

#include <openvdb/openvdb.h>

#include <limits>
#include <optional>

namespace zeta {

/// @brief Render @a grid as vdb_render would (see the file comment for what differs).
/// @details @a stats gets rays, raysHit, spans (primary), samples (primary density
/// evaluations), shadowSamples, terminated (primary rays stopped by the cutoff), seconds
/// (marching), setupSeconds (camera, bitmap, columns, bricks; the intersector where the
/// bitmap cannot serve), threads, and the side data: maskBytes
/// (the leaf bitmap and light columns), brickBytes, bricksFilled and bricksIndexed. The image
/// is the same for any thread count.
/// @a control reports the fraction of rows done and may cancel.
/// @throw InputError for invalid settings, non-uniform or non-linear voxels, or a camera
/// that cannot aim at its target; RenderCancelled if @a control's token is raised.
Image renderVdbRenderModel(const openvdb::FloatGrid& grid, const VdbRenderSettings& s,
                           RenderStats* stats = nullptr, const RenderControl& control = {});


} // namespace zeta
