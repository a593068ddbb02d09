#pragma once
/// @file grid_catalog.h
/// @brief Reading a .vdb file: which grids it holds and reading one of them.

#include "zeta/vdb_file.h"

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

namespace zeta {

/// OpenVDB's one-time registration of grid types; cheap to call again, from any thread.
void initializeOpenVdb();

/// @brief One grid of a file, as listed before its voxels are read.
struct CatalogEntry {
    std::string name;      ///< the grid's name (several grids may share it)
    int duplicate = 0;     ///< K for the K-th grid (from 0) of this name in the file
    std::string selector;  ///< what --grid takes to pick exactly this grid
    std::string type;      ///< OpenVDB value type name, e.g. "float", "vec3s"
    bool scalar = false;   ///< float or double: renderable as density
};

/// @brief The grids of one .vdb file, in file order, read whole when the catalog is made.
/// @throw InputError if the file is missing, is not a VDB file, or is damaged.
class GridCatalog {
public:
    explicit GridCatalog(const std::string& path);

    const std::string& path() const { return mPath; }
    const std::vector<CatalogEntry>& entries() const { return mEntries; }

    /// @brief The entry a --grid selector names ("" picks the default).
    /// @details "" picks the first grid named "density", else the first scalar grid.
    /// @throw InputError listing the grids there are, if none matches.
    const CatalogEntry& select(const std::string& selector) const;
    /// @brief The entry "NAME" or "NAME[K]" names, of any value type (a colour grid's).
    /// @throw InputError listing the grids there are, if none matches.
    const CatalogEntry& find(const std::string& selector) const;

    /// @brief One grid with its voxels: the catalog's own, shared, not a copy.
    /// @throw InputError if @a entry is not one of this catalog's.
    openvdb::GridBase::Ptr read(const CatalogEntry& entry) const;

private:
    std::string mPath;
    std::vector<CatalogEntry> mEntries;
    openvdb::GridPtrVec mGrids;  ///< parallel to mEntries
};

} // namespace zeta
