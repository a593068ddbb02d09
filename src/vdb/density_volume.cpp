#include "vdb/density_volume.h"

#include "vdb/grid_catalog.h"
#include "zeta/error.h"

#include <openvdb/tools/LevelSetUtil.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeta {

DensityVolume
DensityVolume::load(const std::string& path, const std::string& selector, BadVoxelPolicy policy,
                    bool levelSetToFog)
{
    const GridCatalog catalog(path);
    const CatalogEntry& entry = catalog.select(selector);
    return fromGrid(catalog.read(entry), path + ":" + entry.selector, policy, levelSetToFog);
}

DensityVolume
DensityVolume::fromGrid(openvdb::GridBase::Ptr grid, const std::string& label, BadVoxelPolicy policy,
                        bool levelSetToFog)
{
    if (!grid) throw InputError(label + ": no grid");
    DensityVolume volume;
    volume.mLabel = label;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(grid)) {
        volume.mGrid = f;
    } else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(grid)) {
        // Why float: the samplers read float voxels; sums along the ray stay in double.
        auto tree = std::make_shared<openvdb::FloatTree>(d->tree());
        volume.mGrid = openvdb::FloatGrid::create(tree);
        volume.mGrid->setTransform(d->transform().copy());
        volume.mGrid->insertMeta(*d);
        volume.mGrid->setName(d->getName());
    } else {
        throw InputError(label + ": grid is a " + grid->valueType() +
                         " grid; zeta renders scalar float or double grids as density");
    }
    if (!volume.mGrid->transform().isLinear()) {
        throw InputError(label + ": grid has a frustum (non-linear) transform; zeta renders "
                                 "grids with affine transforms only");
    }
    if (volume.mGrid->getGridClass() == openvdb::GRID_LEVEL_SET) {
        if (!levelSetToFog) {
            throw InputError(label + ": grid is a level set, not a fog volume; --from-level-set renders "
                                     "the fog volume openvdb::tools::sdfToFogVolume makes of it");
        }
        // Why a deep copy: the caller's in-memory grid must not change under it.
        volume.mGrid = volume.mGrid->deepCopy();
        openvdb::tools::sdfToFogVolume(*volume.mGrid);
    } else {
        volume.mNotLevelSet = levelSetToFog;
    }
    volume.prepare(policy);
    return volume;
}

void
DensityVolume::prepare(BadVoxelPolicy policy)
{
    GridValues values = scanValues(*mGrid);
    mBadVoxels = values.bad;
    const bool bad = mBadVoxels.total() > 0 || mBadVoxels.badBackground;
    if (bad && policy == BadVoxelPolicy::Refuse) {
        throw InputError(mLabel + ": " + mBadVoxels.describe() +
                         "; density must be finite and non-negative (--sanitize renders them as 0)");
    }
    if (bad) {
        // Why a copy: the grid may be the caller's, in memory; sanitizing must not change it.
        mGrid = mGrid->deepCopy();
        validateVoxels(*mGrid, BadVoxelPolicy::Sanitize);
        values = scanValues(*mGrid);
    }
    mMinValue = values.minValue;
    mMaxValue = values.maxValue;
    mValueVoxels = values.valueVoxels;
}

openvdb::BBoxd
worldBoxOf(const openvdb::CoordBBox& voxels, const openvdb::math::Transform& transform)
{
    openvdb::BBoxd world;
    if (voxels.empty()) return world;
    const openvdb::Vec3d lo = voxels.min().asVec3d(), hi = voxels.max().asVec3d();
    for (int c = 0; c < 8; ++c) {
        const openvdb::Vec3d p((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]);
        world.expand(transform.indexToWorld(p));
    }
    return world;
}

openvdb::BBoxd
DensityVolume::worldBounds() const
{
    return worldBoxOf(mValueVoxels, mGrid->transform());
}

void
DensityVolume::applyWorldTransform(const openvdb::Mat4d& m)
{
    auto transform = mGrid->transform().copy();
    transform->postMult(m);
    const openvdb::Vec3d size = transform->voxelSize();
    if (!(size[0] > 0.0 && size[1] > 0.0 && size[2] > 0.0) || !std::isfinite(size.sum())) {
        throw InputError(mLabel + ": the scene's volume transform makes the grid's voxels degenerate");
    }
    mGrid->setTransform(transform);
}

double
DensityVolume::minVoxelSize() const
{
    const openvdb::Vec3d s = mGrid->voxelSize();
    return std::min({s[0], s[1], s[2]});
}

void
noteLoading(const DensityVolume& volume, std::vector<std::string>& warnings, const char* verb)
{
    if (volume.notLevelSet()) {
        warnings.push_back(volume.label() + ": --from-level-set: the grid is not a level set (class " +
                           openvdb::GridBase::gridClassToString(volume.grid().getGridClass()) + "); " + verb +
                           " as it is");
    }
    if (volume.badVoxels().total() > 0 || volume.badVoxels().badBackground) {
        warnings.push_back(volume.label() + ": " + volume.badVoxels().describe() + " " + verb + " as 0 (--sanitize)");
    }
}

} // namespace zeta
