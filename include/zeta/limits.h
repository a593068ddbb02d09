#pragma once
/// @file limits.h
/// @brief Every limit a render's input must stay within, in one place: the library's
/// validation, the scene file, the CLI and the Python module all check against these.

#include <cstddef>
#include <cstdint>

namespace zeta {

/// Largest image side, in pixels (either model).
constexpr int kMaxImageSide = 1 << 16;
/// Most pixels one image (or one --crop / --tile part) may hold: 32768^2 (4 GiB of RGBA).
constexpr std::uint64_t kMaxImagePixels = std::uint64_t(32768) * 32768;
/// Most samples a render may need by the estimate: about 1000 core-hours at 30 M/s a core.
constexpr double kMaxRenderSamples = 1e14;
/// Most samples one primary ray takes; a longer march stops there (RenderStats::cappedRays).
constexpr std::int64_t kMaxRaySamples = std::int64_t(1) << 24;
/// Largest 1 - zeta table, in intervals.
constexpr int kMaxTableSize = 1 << 24;
/// Most samples of a deep pixel (--deep-samples): each takes 24 bytes and more per layer.
constexpr int kMaxDeepSamples = 4096;
/// Most rays a pixel takes for motion blur (--motion-samples).
constexpr int kMaxMotionSamples = 4096;
/// Most paths a pixel takes (--spp, and --tolerance's doubling in path mode).
constexpr int kMaxPathSamples = 1 << 20;
/// Most scattering events of a path (--max-bounces).
constexpr int kMaxPathBounces = 1 << 16;
/// Most worker threads a render asks TBB for.
constexpr int kMaxThreads = 4096;
/// Lights a scene may hold: every primary sample loops over all of them.
constexpr std::size_t kMaxLights = 64;
/// Widest field of view a pinhole camera has, degrees (exclusive).
constexpr double kMaxFovDegrees = 180.0;
/// Widest node spacing of vdb_render's shadow cache, voxels: one node per leaf edge.
constexpr int kMaxShadowCacheSpacing = 8;
/// Largest radius of `zeta cloud`, voxels: a 32768^3 bounding box.
constexpr int kMaxFractalCloudRadius = 16384;
/// Most octaves of `zeta cloud`: 16 doublings span a factor 32768 in frequency, more than any grid.
constexpr int kMaxFractalCloudOctaves = 16;

} // namespace zeta
