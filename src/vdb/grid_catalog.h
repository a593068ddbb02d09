#pragma once
/// @file grid_catalog.h
/// @brief Reading a .vdb file: which grids it holds and reading one of them.

#include "zeta/vdb_file.h"

#include <openvdb/openvdb.h>

#include <optional>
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
    /// The catalog of @a grids, already read from @a path (in file order).
    GridCatalog(const std::string& path, openvdb::GridPtrVec grids);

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
    /// The entries of mGrids: names, selectors (NAME[K] for repeated names), types.
    void listEntries();

    std::string mPath;
    std::vector<CatalogEntry> mEntries;
    openvdb::GridPtrVec mGrids;  ///< parallel to mEntries
};

/// @brief What `zeta info` prints of @a catalog (vdb_file.cpp; describeVdbFile()).
std::string describeCatalog(const GridCatalog& catalog);

/// @brief describeCatalog() of @a path as a child of the reader process makes it, so that the
/// grids are built there alone; nullopt where there is no reader process (sandboxed reads
/// off) or its child could not write the text (the caller then reads the file itself).
/// @throw InputError if the child refused the file (missing, not a VDB file, damaged).
std::optional<std::string> describeInSandbox(const std::string& path);

} // namespace zeta
