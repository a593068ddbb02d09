/// @file vdb_file.cpp
/// @brief zeta/vdb_file.h: describing, converting and writing .vdb files.

#include "zeta/vdb_file.h"

#include "core/format.h"
#include "core/stopwatch.h"
#include "vdb/density_volume.h"
#include "vdb/grid_catalog.h"
#include "zeta/error.h"
#include "zeta/files.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>

#include <chrono>
#include <filesystem>
#include <sstream>

namespace zeta {

namespace {

std::string
bytes(openvdb::Index64 n)
{
    std::ostringstream os;
    os.precision(3);
    if (n >= (1u << 20)) os << double(n) / double(1u << 20) << " MiB";
    else os << double(n) / 1024.0 << " KiB";
    return os.str();
}

template <typename GridT>
void
describeScalar(std::ostream& os, const GridT& grid)
{
    // OpenVDB's threaded counts: a cloud of tens of millions of voxels costs milliseconds.
    os << "  active tiles  " << openvdb::tools::countActiveTiles(grid.tree()) << "\n";
    if (grid.tree().activeVoxelCount() > 0) {
        const auto range = openvdb::tools::minMax(grid.tree());
        os << "  value range   " << range.min() << " .. " << range.max() << " (active values)\n";
    } else {
        os << "  value range   none (no active values)\n";
    }
    os << "  background    " << grid.background() << "\n";
}

void
describeGrid(std::ostream& os, const CatalogEntry& e, const openvdb::GridBase& g)
{
    const openvdb::CoordBBox active = g.evalActiveVoxelBoundingBox();
    os << "grid '" << e.selector << "'\n"
       << "  type          " << e.type << (e.scalar ? " (scalar: renderable)" : "") << "\n"
       << "  class         " << openvdb::GridBase::gridClassToString(g.getGridClass()) << "\n"
       << "  voxel size    " << tuple(g.voxelSize(), ", ") << (g.hasUniformVoxels() ? " (uniform)" : " (non-uniform)") << "\n"
       << "  transform     " << g.transform().mapType() << (g.transform().isLinear() ? "" : " (frustum)") << "\n";
    if (g.transform().isLinear()) {
        const openvdb::Mat4d m = g.transform().baseMap()->getAffineMap()->getMat4();
        for (int r = 0; r < 4; ++r) {
            os << (r == 0 ? "  index->world  " : "                ");
            for (int c = 0; c < 4; ++c) os << m(r, c) << (c < 3 ? " " : "\n");
        }
    }
    os << "  active voxels " << g.activeVoxelCount() << "\n";
    os << "  index bbox    " << boxText(active) << "\n";
    if (!active.empty()) {
        const openvdb::BBoxd world = worldBoxOf(active, g.transform());
        os << "  world bbox    " << tuple(world.min(), ", ") << " -> " << tuple(world.max(), ", ") << "\n";
    }
    if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(g.copyGrid())) {
        os << "  leaf nodes    " << f->tree().leafCount() << "\n";
        describeScalar(os, *f);
    } else if (auto d = openvdb::gridConstPtrCast<openvdb::DoubleGrid>(g.copyGrid())) {
        os << "  leaf nodes    " << d->tree().leafCount() << "\n";
        describeScalar(os, *d);
    }
    os << "  stored as     " << (g.saveFloatAsHalf() ? "half float" : "full precision") << "\n";
    os << "  memory        " << bytes(g.memUsage()) << " in memory\n";
}

/// Refuses, before any work, an output that is not a .vdb or cannot be written.
void
checkVdbOutput(const std::string& path)
{
    if (!hasExtension(path, ".vdb")) throw InputError("--out " + path + ": the output must end in .vdb");
    checkWritable(path);
}

/// Writes @a grid alone to @a path, atomically, and describes what was written.
WrittenGrid
writeGrid(const openvdb::FloatGrid::ConstPtr& ptr, const std::string& path,
          const openvdb::GridBase::ConstPtr& beside = nullptr)
{
    const openvdb::FloatGrid& grid = *ptr;
    writeAtomically(path, [&](const std::string& tmp) {
        openvdb::io::File file(tmp);
        openvdb::GridCPtrVec grids{ptr};
        if (beside) grids.push_back(beside);
        file.write(grids);
        file.close();
    });
    WrittenGrid w;
    w.name = grid.getName();
    w.gridClass = openvdb::GridBase::gridClassToString(grid.getGridClass());
    w.activeVoxels = grid.activeVoxelCount();
    // Tiles only: the iterator stops above the leaves, so a cloud of tens of millions of
    // voxels costs its nodes here, not its voxels.
    auto tile = grid.tree().cbeginValueOn();
    tile.setMaxDepth(tile.getLeafDepth() - 1);
    for (; tile; ++tile) ++w.activeTiles;
    w.indexBox = boxText(grid.evalActiveVoxelBoundingBox());
    w.memoryMiB = double(grid.memUsage()) / double(1u << 20);
    if (w.activeVoxels == 0) w.warnings.push_back(path + ": the grid has no active voxels (it renders empty)");
    return w;
}

} // namespace

std::string
describeCatalog(const GridCatalog& catalog)
{
    std::ostringstream os;
    os << catalog.path() << ": " << catalog.entries().size() << " grid" << (catalog.entries().size() == 1 ? "" : "s")
       << "\n";
    for (const auto& e : catalog.entries()) describeGrid(os, e, *catalog.read(e));
    return os.str();
}

std::string
describeVdbFile(const std::string& path)
{
    // Described where it was read (the reader's child) when it can be: the grids are then
    // built once, and never in this process.
    if (auto text = describeInSandbox(path)) return *std::move(text);
    return describeCatalog(GridCatalog(path));
}

WrittenGrid
convertVolume(const ConvertJob& job)
{
    // Decide the output before any work, so a bad path costs nothing and writes nothing.
    checkVdbOutput(job.output);
    std::error_code ec;
    if (std::filesystem::equivalent(job.output, job.input, ec)) {
        throw InputError("--out " + job.output + ": is the input file");
    }

    const auto t0 = Clock::now();
    const DensityVolume volume = DensityVolume::load(
        job.input, job.grid, job.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse, job.fromLevelSet);
    std::vector<std::string> warnings;
    noteLoading(volume, warnings, "written");

    // Why a shallow copy: the tree is shared, only the grid's own metadata changes. Full
    // precision, because converted values (the fog ramp) need not be representable as half.
    openvdb::FloatGrid::Ptr grid = openvdb::ConstPtrCast<openvdb::FloatGrid>(volume.gridPtr())->copy();
    grid->setSaveFloatAsHalf(false);
    grid->insertMeta("zeta:converted_from", openvdb::StringMetadata(volume.label()));
    WrittenGrid w = writeGrid(grid, job.output);
    w.source = volume.label();
    w.seconds = secondsSince(t0);
    w.warnings.insert(w.warnings.begin(), warnings.begin(), warnings.end());
    return w;
}

WrittenGrid
writeFractalCloud(const FractalCloudSettings& s, const std::string& path)
{
    validate(s);
    checkVdbOutput(path);
    initializeOpenVdb();
    const auto t0 = Clock::now();
    const openvdb::FloatGrid::Ptr grid = makeFractalCloud(s);
    const double generated = secondsSince(t0);
    // Full precision: the renderer's accuracy checks compare against these exact values.
    grid->setSaveFloatAsHalf(false);
    const openvdb::Vec3SGrid::Ptr velocity = makeFractalCloudVelocity(s, *grid);
    if (velocity) velocity->setSaveFloatAsHalf(false);
    WrittenGrid w = writeGrid(grid, path, velocity);
    if (velocity) w.velocity = velocity->getName() + " (" + str(velocity->activeVoxelCount()) + " active voxels)";
    w.seconds = generated;
    return w;
}

} // namespace zeta
