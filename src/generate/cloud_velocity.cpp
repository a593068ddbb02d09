/// @file cloud_velocity.cpp
/// @brief The velocity `zeta cloud` writes beside its density: a drift and a turn about y.

#include "zeta/fractal_cloud.h"

#include <openvdb/tools/Morphology.h>
#include <openvdb/tree/LeafManager.h>

namespace zeta {

openvdb::Vec3SGrid::Ptr
makeFractalCloudVelocity(const FractalCloudSettings& s, const openvdb::FloatGrid& density)
{
    if (s.drift == openvdb::Vec3d(0.0) && s.swirl == 0.0) return nullptr;
    auto v = openvdb::Vec3SGrid::create(openvdb::Vec3s(s.drift));
    v->setName("vel");
    v->setTransform(density.transform().copy());
    v->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    if (s.swirl == 0.0) return v;
    // The density's leaves grown by the apron, each voxel its own turning velocity.
    v->tree().topologyUnion(density.tree());
    v->tree().voxelizeActiveTiles();
    openvdb::tools::dilateActiveValues(v->tree(), kCloudVelocityApron, openvdb::tools::NN_FACE, openvdb::tools::IGNORE_TILES);
    openvdb::tree::LeafManager<openvdb::Vec3STree> leaves(v->tree());
    leaves.foreach([&](openvdb::Vec3STree::LeafNodeType& leaf, std::size_t) {
        for (auto it = leaf.beginValueOn(); it; ++it) {
            const openvdb::Vec3d p = it.getCoord().asVec3d() * s.voxelSize;
            it.setValue(openvdb::Vec3s(s.drift + openvdb::Vec3d(p[2], 0.0, -p[0]) * s.swirl));
        }
    });
    return v;
}

} // namespace zeta
