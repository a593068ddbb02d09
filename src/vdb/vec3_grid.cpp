#include "vdb/vec3_grid.h"

namespace zeta {

openvdb::Vec3SGrid::Ptr
floatVec3Copy(const openvdb::GridBase::Ptr& grid)
{
    if (auto s = openvdb::gridPtrCast<openvdb::Vec3SGrid>(grid)) return s->deepCopy();
    auto d = openvdb::gridPtrCast<openvdb::Vec3DGrid>(grid);
    if (!d) return nullptr;
    auto out = openvdb::Vec3SGrid::create(openvdb::Vec3s(d->background()));
    out->setTree(std::make_shared<openvdb::Vec3STree>(d->tree(), openvdb::Vec3s(d->background()), openvdb::TopologyCopy()));
    auto acc = out->getAccessor();
    for (auto v = d->cbeginValueAll(); v; ++v) {
        if (v.isVoxelValue()) {
            acc.setValueOnly(v.getCoord(), openvdb::Vec3s(*v));
        } else {
            openvdb::CoordBBox tile;
            v.getBoundingBox(tile);
            out->tree().fill(tile, openvdb::Vec3s(*v), v.isValueOn());
        }
    }
    out->setTransform(d->transform().copy());
    out->setName(d->getName());
    return out;
}

} // namespace zeta
