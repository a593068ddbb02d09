#pragma once
/// @file tree_voxels.h
/// @brief A voxel source that reads the tree itself, the reference the renderer's bricks and
/// dense copies are tested (and benchmarked) against.

#include "vdb/samplers.h"

#include <openvdb/openvdb.h>

namespace zeta {

/// @brief Voxel source reading the sparse tree through a (per-thread) value accessor.
class TreeVoxels {
public:
    explicit TreeVoxels(const openvdb::FloatTree& tree) : mAccessor(tree) {}
    float value(const openvdb::Coord& ijk) { return mAccessor.getValue(ijk); }
    void stencil(const openvdb::Coord& c, float v[8]) { cornerValues(*this, c, v); }

private:
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> mAccessor;
};

} // namespace zeta
