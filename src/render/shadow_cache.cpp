#include "render/shadow_cache.h"

#include <openvdb/tools/Morphology.h>

namespace zeta {

std::unique_ptr<LazyVoxelCache>
makeShadowCache(const SpanTopology& topology)
{
    openvdb::BoolTree voxels = topology.voxelMask();
    if (topology.sampler() == SamplerKind::Nearest) {
        openvdb::tools::dilateActiveValues(voxels, 1, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
    }
    // Why voxelize tiles: D varies across a tile though its density does not.
    voxels.voxelizeActiveTiles();
    return std::make_unique<LazyVoxelCache>(voxels);
}

} // namespace zeta
