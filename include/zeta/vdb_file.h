#pragma once
/// @file vdb_file.h
/// @brief .vdb files as zeta reads and writes them: describing a file's grids (`zeta info`),
/// writing the density grid as zeta loads it (`zeta convert`), writing a generated cloud
/// (`zeta cloud`), and the sandboxed first read that keeps a damaged file from crashing the
/// process.

#include "zeta/fractal_cloud.h"

#include <cstdint>
#include <string>
#include <vector>

namespace zeta {

/// @brief Whether every file zeta reads is first read in a child of a reader process, so a
/// file that crashes OpenVDB's reader (a damaged chunk size overruns its buffer in OpenVDB
/// 10) or makes it allocate a damaged length is refused, in the time the child takes,
/// instead of taking the process down. Turning it on forks the reader process: do it while
/// the process has one thread and before anything has used TBB (the CLI does it at
/// startup). Off by default.
void setSandboxedReads(bool on);

/// @brief What `zeta info` prints of @a path: each grid's selector, type, class, voxel size,
/// transform, active voxels, index and world boxes, leaves, tiles, value range, storage and
/// memory, one grid after another.
/// @throw InputError if the file is missing, is not a VDB file, or is damaged.
std::string describeVdbFile(const std::string& path);

/// @brief What convertVolume() reads and writes.
struct ConvertJob {
    std::string input;   ///< .vdb file
    std::string output;  ///< .vdb file, written atomically in full precision
    std::string grid;    ///< selector of the density grid ("" : 'density', else the first scalar grid)
    bool fromLevelSet = false;  ///< turn a level set into the fog volume sdfToFogVolume makes of it
    bool sanitize = false;      ///< write NaN, infinite and negative voxels as 0 instead of refusing
};

/// @brief What a written .vdb holds.
struct WrittenGrid {
    std::string name;                   ///< the grid's name
    std::string source;                 ///< convertVolume(): the grid it came from, "file.vdb:name"
    std::string gridClass;              ///< "fog volume", "level set", ...
    std::uint64_t activeVoxels = 0;
    std::uint64_t activeTiles = 0;
    std::string indexBox;               ///< "[x,y,z] -> [x,y,z] (WxHxD)", or "empty"
    double memoryMiB = 0.0;             ///< in memory
    double seconds = 0.0;               ///< to make it (writeFractalCloud(): to generate)
    std::string velocity;               ///< writeFractalCloud(): the velocity grid written beside, if any
    std::vector<std::string> warnings;  ///< sanitized voxels; an empty grid
};

/// @brief The density grid of @a job.input exactly as a render loads it (float, validated or
/// sanitized, a level set as fog), written to @a job.output so that rendering it gives the
/// image rendering the input gives.
/// @throw InputError naming the option or file: an output that is not .vdb, is the input or
///        cannot be written (before anything is read), a grid that does not load.
WrittenGrid convertVolume(const ConvertJob& job);

/// @brief makeFractalCloud(@a s) written to @a path in full precision.
/// @throw InputError for invalid settings or an output that is not .vdb or cannot be
///        written, before anything is generated.
WrittenGrid writeFractalCloud(const FractalCloudSettings& s, const std::string& path);

} // namespace zeta
