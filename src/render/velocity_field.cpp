#include "render/velocity_field.h"

#include "core/format.h"
#include "vdb/grid_catalog.h"
#include "vdb/vec3_grid.h"
#include "zeta/error.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace zeta {

namespace {

/// The names a velocity is found by, in order: Houdini's and most simulators'.
constexpr const char* kVelocityNames[] = {"vel", "v"};

/// Three scalar grids as one vec3 grid over the union of their topologies.
openvdb::Vec3SGrid::Ptr
combined(const openvdb::GridBase::Ptr (&axes)[3], const std::string& label)
{
    openvdb::FloatGrid::ConstPtr f[3];
    for (int a = 0; a < 3; ++a) {
        f[a] = openvdb::gridConstPtrCast<openvdb::FloatGrid>(axes[a]);
        if (!f[a]) throw InputError(label + "." + "xyz"[a] + ": a velocity component must hold floats, this one holds " + axes[a]->valueType());
        if (f[a]->transform() != f[0]->transform()) throw InputError(label + ": its components' transforms differ");
    }
    auto out = openvdb::Vec3SGrid::create(openvdb::Vec3s(f[0]->background(), f[1]->background(), f[2]->background()));
    out->setTransform(f[0]->transform().copy());
    for (int a = 0; a < 3; ++a) out->tree().topologyUnion(f[a]->tree());
    for (auto leaf = out->tree().beginLeaf(); leaf; ++leaf) {
        for (auto v = leaf->beginValueAll(); v; ++v) {
            const openvdb::Coord c = v.getCoord();
            v.setValue(openvdb::Vec3s(f[0]->tree().getValue(c), f[1]->tree().getValue(c), f[2]->tree().getValue(c)));
        }
    }
    for (auto t = out->tree().beginValueOn(); t; ++t) {
        if (t.isVoxelValue()) continue;
        const openvdb::Coord c = t.getCoord();
        t.setValue(openvdb::Vec3s(f[0]->tree().getValue(c), f[1]->tree().getValue(c), f[2]->tree().getValue(c)));
    }
    return out;
}

/// @a grid checked as the velocity of @a density.
openvdb::Vec3SGrid::Ptr
checked(openvdb::Vec3SGrid::Ptr grid, const std::string& label, const DensityVolume& density)
{
    if (grid->transform() != density.grid().transform()) {
        throw InputError(label + ": its transform differs from that of the density grid " + density.label() +
                         "; zeta samples both in one index space");
    }
    auto finite = [](const openvdb::Vec3s& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); };
    if (!finite(grid->background())) throw InputError(label + ": the velocity grid's background must be finite");
    for (auto v = grid->cbeginValueAll(); v; ++v) {
        if (!finite(*v)) {
            throw InputError(label + ": velocity " + str(openvdb::Vec3d(*v)) + " at " + str(v.getCoord().asVec3d()) +
                             " must be finite");
        }
    }
    return grid;
}

const CatalogEntry*
entryNamed(const GridCatalog& catalog, const std::string& name)
{
    for (const CatalogEntry& e : catalog.entries()) {
        if (e.selector == name) return &e;
    }
    return nullptr;
}

} // namespace

openvdb::Vec3SGrid::Ptr
velocityGridOf(const openvdb::GridBase::Ptr& grid, const std::string& label, const DensityVolume& density)
{
    openvdb::Vec3SGrid::Ptr v = floatVec3Copy(grid);
    if (!v) throw InputError(label + ": a velocity grid must hold vec3 values, this one holds " + grid->valueType());
    return checked(v, label, density);
}

openvdb::Vec3SGrid::Ptr
loadVelocityGrid(const std::string& file, const std::string& selector, const DensityVolume& density)
{
    const GridCatalog catalog(file);
    // A grid by that name (any type: a scalar one is refused by name), else three components.
    auto byStem = [&](const std::string& stem) -> openvdb::Vec3SGrid::Ptr {
        if (const CatalogEntry* e = entryNamed(catalog, stem)) return velocityGridOf(catalog.read(*e), file + ":" + e->name, density);
        const CatalogEntry* axes[3] = {entryNamed(catalog, stem + ".x"), entryNamed(catalog, stem + ".y"),
                                       entryNamed(catalog, stem + ".z")};
        if (!axes[0] || !axes[1] || !axes[2]) return nullptr;
        const openvdb::GridBase::Ptr grids[3] = {catalog.read(*axes[0]), catalog.read(*axes[1]), catalog.read(*axes[2])};
        return checked(combined(grids, file + ":" + stem), file + ":" + stem, density);
    };
    if (!selector.empty()) {
        if (auto v = byStem(selector)) return v;
        throw InputError(file + ": no velocity grid '" + selector + "' (a vec3 grid, or float grids " + selector +
                         ".x " + selector + ".y " + selector + ".z)");
    }
    for (const char* name : kVelocityNames) {
        if (auto v = byStem(name)) return v;
    }
    throw InputError(file + ": --motion-blur needs a velocity grid: a vec3 grid 'vel' or 'v', or float grids "
                            "'vel.x' 'vel.y' 'vel.z' (or 'v.x' ...); name another with --velocity");
}

double
maxSpeed(const openvdb::Vec3SGrid& velocity)
{
    double speed = openvdb::Vec3d(velocity.background()).length();
    for (auto v = velocity.cbeginValueAll(); v; ++v) speed = std::max(speed, openvdb::Vec3d(*v).length());
    return speed;
}

} // namespace zeta
