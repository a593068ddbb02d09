#include "vdb/grid_catalog.h"

#include "core/error.h"

#include <openvdb/io/File.h>
#include <openvdb/io/GridDescriptor.h>

#include <filesystem>
#include <map>
#include <sstream>

namespace zeta {

namespace {

/// OpenVDB's library-wide registration of grid types, done once before any read.
void
initializeOpenVdb()
{
    static const bool once = [] {
        openvdb::initialize();
        return true;
    }();
    (void)once;
}

std::string
describeEntries(const std::vector<CatalogEntry>& entries)
{
    std::ostringstream os;
    const char* sep = "";
    for (const auto& e : entries) {
        os << sep << "'" << e.selector << "' (" << e.type << ")";
        sep = ", ";
    }
    return entries.empty() ? std::string("none") : os.str();
}

/// The name io::File knows the K-th grid of a name by.
std::string
uniqueName(const CatalogEntry& e)
{
    return e.duplicate == 0 ? e.name : openvdb::io::GridDescriptor::addSuffix(e.name, e.duplicate);
}

} // namespace

GridCatalog::GridCatalog(const std::string& path) : mPath(path)
{
    initializeOpenVdb();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a .vdb file");

    try {
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        const openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
        std::map<std::string, int> seen;
        for (const auto& g : *grids) {
            CatalogEntry e;
            e.name = g->getName();
            e.duplicate = seen[e.name]++;
            e.selector = e.duplicate == 0 ? e.name : e.name + "[" + std::to_string(e.duplicate) + "]";
            e.type = g->valueType();
            e.scalar = g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>();
            mEntries.push_back(std::move(e));
        }
        file.close();
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path + ": not a readable VDB file (" + e.what() + ")");
    }
    // A grid named NAME[K] by its author would shadow our duplicate selectors.
    for (auto& e : mEntries) {
        if (e.duplicate > 0 || e.name.find('[') == std::string::npos) continue;
        e.selector = e.name + "[0]";
    }
}

const CatalogEntry&
GridCatalog::select(const std::string& selector) const
{
    if (selector.empty()) {
        for (const auto& e : mEntries) {
            if (e.name == "density" && e.scalar) return e;
        }
        for (const auto& e : mEntries) {
            if (e.scalar) return e;
        }
        throw InputError(mPath + ": no scalar float or double grid to render (grids: " +
                         describeEntries(mEntries) + ")");
    }
    for (const auto& e : mEntries) {
        if (e.selector == selector || (e.duplicate == 0 && e.name + "[0]" == selector)) {
            if (!e.scalar) {
                throw InputError(mPath + ": grid '" + selector + "' is a " + e.type +
                                 " grid; zeta renders scalar float or double grids as density");
            }
            return e;
        }
    }
    throw InputError(mPath + ": no grid '" + selector + "' (grids: " + describeEntries(mEntries) + ")");
}

openvdb::GridBase::Ptr
GridCatalog::read(const CatalogEntry& entry) const
{
    try {
        openvdb::io::File file(mPath);
        file.open(/*delayLoad=*/false);
        openvdb::GridBase::Ptr grid = file.readGrid(uniqueName(entry));
        file.close();
        if (!grid) throw InputError(mPath + ": grid '" + entry.selector + "' could not be read");
        return grid;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(mPath + ": grid '" + entry.selector + "' is damaged (" + e.what() + ")");
    }
}

} // namespace zeta
