#pragma once
/// @file vdb_render_options.h
/// @brief The options of `zeta render --model vdb_render`: vdb_render's names, meanings and
/// defaults, parsed strictly.

#include "zeta/vdb_render.h"

#include <CLI/CLI.hpp>

#include <string>

namespace zeta::cli {

/// vdb_render option values as typed (empty = not given).
struct VdbRenderArgs {
    std::string absorb, scatter, light, gain, cutoff, shadowstep, translate, rotate, focal, aperture, camera, frame,
        near, far, cacheSpacing;
};

/// @brief Registers --absorb --scatter --light --gain --cutoff --shadowstep --translate --rotate
/// --focal --aperture --camera --frame --near --far (and zeta's --shadow-cache-spacing, for
/// --shadows cache) on @a cmd, storing into @a args.
void addVdbRenderOptions(CLI::App* cmd, VdbRenderArgs& args);

/// @brief The settings of @a a plus the render command's shared options.
/// @details The render command already owns --step, --lookat, --up, --fov, --res and --threads
/// with zeta's semantics; their raw strings (empty = not given) take vdb_render's meaning and
/// defaults here: --step in voxels (default 1), --fov horizontal in degrees (default from
/// --focal), --res 1920x1080, --lookat instead of aiming at the active voxels' centre.
/// --light takes X,Y,Z or X,Y,Z,R,G,B; with three numbers the colour stays 0.7,0.7,0.7
/// (vdb_render reads past the end of its vector there). --absorb and --scatter take R,G,B or
/// one number for all channels, as vdb_render.
/// @throw InputError naming the option for text that does not parse, for --fov with --focal
/// and --lookat with --rotate (exclusive in vdb_render too), and for values validate() refuses.
VdbRenderSettings vdbRenderSettings(const VdbRenderArgs& a, const std::string& step, const std::string& lookat,
                                    const std::string& up, const std::string& fov, const std::string& res,
                                    const std::string& threads);

} // namespace zeta::cli
