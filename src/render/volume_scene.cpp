#include "render/volume_scene.h"

#include "core/format.h"
#include "core/vector_checks.h"
#include "render/velocity_field.h"
#include "vdb/grid_catalog.h"
#include "vdb/vec3_grid.h"
#include "zeta/error.h"

#include <cmath>
#include <sstream>

namespace zeta {

namespace {

bool
positive(const openvdb::Vec3d& v)
{
    return v[0] > 0.0 || v[1] > 0.0 || v[2] > 0.0;
}

/// The vec3 grid @a selector of @a file as float colours, checked: same index space as the
/// density, every value finite and >= 0.
openvdb::Vec3SGrid::Ptr
colorGridOf(const openvdb::GridBase::Ptr& base, const std::string& label, const std::string& type,
            const DensityVolume& density)
{
    // Colours need no double precision: converted, as density grids are.
    const openvdb::Vec3SGrid::Ptr grid = floatVec3Copy(base);
    if (!grid) throw InputError(label + ": a colour grid must hold vec3 values, this one holds " + type);
    if (grid->transform() != density.grid().transform()) {
        throw InputError(label + ": its transform differs from that of the density grid " + density.label() +
                         "; zeta samples both in one index space");
    }
    auto bad = [](const openvdb::Vec3s& c) {
        return !(c[0] >= 0.0f && c[1] >= 0.0f && c[2] >= 0.0f) || !std::isfinite(c[0] + c[1] + c[2]);
    };
    if (bad(grid->background())) throw InputError(label + ": the colour grid's background must be finite and >= 0");
    for (auto v = grid->cbeginValueAll(); v; ++v) {
        if (bad(*v)) {
            throw InputError(label + ": colour " + str(openvdb::Vec3d(*v)) + " at " + str(v.getCoord().asVec3d()) +
                             " must be finite and >= 0");
        }
    }
    return grid;
}

openvdb::Vec3SGrid::Ptr
loadColorGrid(const std::string& file, const std::string& selector, const DensityVolume& density)
{
    const GridCatalog catalog(file);
    const CatalogEntry& entry = catalog.find(selector);
    return colorGridOf(catalog.read(entry), file + ":" + entry.name, entry.type, density);
}

/// The grid's name, or "in-memory GRID" where it has none, for messages.
std::string
memoryLabel(const openvdb::GridBase::Ptr& grid, const char* role)
{
    const std::string name = grid->getName();
    return name.empty() ? std::string("in-memory ") + role + " grid" : name;
}

} // namespace

VolumeScene
VolumeScene::emissionAbsorption(DensityVolume density, double extinction, const openvdb::Vec3d& source)
{
    VolumeScene scene{std::move(density)};
    scene.medium.sigmaA = openvdb::Vec3d(extinction);
    scene.medium.sigmaS = openvdb::Vec3d(0.0);
    scene.medium.source = source;
    return scene;
}

VolumeScene
VolumeScene::load(const Scene& scene)
{
    const VolumeBinding& b = scene.volume;
    const BadVoxelPolicy policy = b.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse;
    VolumeScene vs{DensityVolume::load(b.file, b.density, policy, b.fromLevelSet)};
    if (b.emission && b.temperature) {
        throw InputError(b.file + ": bind either an emission grid ('" + *b.emission + "') or a temperature grid ('" +
                         *b.temperature + "'), not both");
    }
    if (b.emission || b.temperature) {
        const std::string& selector = b.emission ? *b.emission : *b.temperature;
        // The density's own grid (a level set's fog is not its distances): shared, not read again.
        vs.fieldIsDensity = !b.fromLevelSet && selector == b.density;
        vs.field.emplace(vs.fieldIsDensity ? vs.density : DensityVolume::load(b.file, selector, policy));
        vs.fieldRole = b.emission ? FieldRole::Emission : FieldRole::Temperature;
    }
    if (b.color) vs.color = loadColorGrid(b.file, *b.color, vs.density);
    if (scene.settings.motion.enabled) vs.velocity = loadVelocityGrid(b.file, b.velocity.value_or(""), vs.density);
    vs.finish(scene);
    return vs;
}

VolumeScene
VolumeScene::fromGrids(const Scene& scene, const VolumeGrids& grids)
{
    const VolumeBinding& b = scene.volume;
    if (!grids.density) throw InputError("in-memory grids: no density grid given");
    const BadVoxelPolicy policy = b.sanitize ? BadVoxelPolicy::Sanitize : BadVoxelPolicy::Refuse;
    VolumeScene vs{DensityVolume::fromGrid(grids.density, memoryLabel(grids.density, "density"), policy, b.fromLevelSet)};
    if (grids.emission && grids.temperature) {
        throw InputError(memoryLabel(grids.emission, "emission") + ", " + memoryLabel(grids.temperature, "temperature") +
                         ": give either an emission grid or a temperature grid, not both");
    }
    if (const openvdb::GridBase::Ptr& field = grids.emission ? grids.emission : grids.temperature) {
        const char* role = grids.emission ? "emission" : "temperature";
        vs.fieldIsDensity = !b.fromLevelSet && field == grids.density;
        vs.field.emplace(vs.fieldIsDensity ? vs.density : DensityVolume::fromGrid(field, memoryLabel(field, role), policy));
        vs.fieldRole = grids.emission ? FieldRole::Emission : FieldRole::Temperature;
    }
    if (grids.color) {
        vs.color = colorGridOf(grids.color, memoryLabel(grids.color, "colour"), grids.color->valueType(), vs.density);
    }
    if (scene.settings.motion.enabled) {
        if (!grids.velocity) throw InputError("in-memory grids: motion blur needs a velocity grid (VolumeGrids::velocity)");
        vs.velocity = velocityGridOf(grids.velocity, memoryLabel(grids.velocity, "velocity"), vs.density);
    }
    vs.finish(scene);
    return vs;
}

void
VolumeScene::finish(const Scene& scene)
{
    const VolumeBinding& b = scene.volume;
    // Why one index space: the field is sampled at the density's index positions.
    if (field && field->grid().transform() != density.grid().transform()) {
        throw InputError(field->label() + ": its transform differs from that of the density grid " +
                         density.label() + "; zeta samples both in one index space");
    }
    if (b.transform) {
        density.applyWorldTransform(*b.transform);
        if (field && !fieldIsDensity) field->applyWorldTransform(*b.transform);  // a shared grid moves once
        if (color) {
            auto transform = color->transform().copy();
            transform->postMult(*b.transform);
            color->setTransform(transform);
        }
        if (velocity) {
            // World vectors turn and scale with the world: v' = v M (OpenVDB's row vectors).
            auto transform = velocity->transform().copy();
            transform->postMult(*b.transform);
            velocity->setTransform(transform);
            // Every value first (inactive ones too), then the root's background.
            auto turn = [&](const openvdb::Vec3s& v) { return openvdb::Vec3s(b.transform->transform3x3(openvdb::Vec3d(v))); };
            const openvdb::Vec3s background = turn(velocity->background());
            for (auto v = velocity->beginValueAll(); v; ++v) v.setValue(turn(*v));
            velocity->tree().root().setBackground(background, /*updateChildNodes=*/false);
        }
    }
    medium = scene.medium;
    transferFunction = scene.transferFunction;
    lights = scene.lights;
    ambient = scene.ambient;
    validate();
}

void
VolumeScene::validate() const
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    const Medium& m = medium;
    if (!isFiniteNonNegative(m.sigmaA)) fail("medium absorption " + str(m.sigmaA) + ": must be finite and >= 0");
    if (!isFiniteNonNegative(m.sigmaS)) fail("medium scattering " + str(m.sigmaS) + ": must be finite and >= 0");
    if (!(m.densityScale >= 0.0) || !std::isfinite(m.densityScale)) fail("medium density scale: must be finite and >= 0");
    if (!std::isfinite(m.source.sum())) fail("medium source " + str(m.source) + ": must be finite");
    if (!(m.emissionScale >= 0.0) || !std::isfinite(m.emissionScale)) fail("medium emission scale: must be finite and >= 0");
    if (!isFiniteNonNegative(m.emissionColor)) fail("medium emission colour " + str(m.emissionColor) + ": must be >= 0");
    if (!(std::abs(m.anisotropy) < 1.0)) fail("medium anisotropy: must be in (-1, 1)");
    if (m.blackbody) {
        const BlackbodyMapping& bb = *m.blackbody;
        if (!std::isfinite(bb.temperatureScale) || !std::isfinite(bb.temperatureOffset)) {
            fail("medium blackbody temperature scale and offset: must be finite");
        }
        if (!(bb.intensity >= 0.0) || !std::isfinite(bb.intensity)) fail("medium blackbody intensity: must be >= 0");
    }
    if (fieldRole == FieldRole::Temperature && !m.blackbody) {
        fail(field->label() + ": a temperature grid needs the medium's blackbody mapping");
    }
    if (!isFiniteNonNegative(ambient)) fail("ambient " + str(ambient) + ": must be finite and >= 0");
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        const std::string name = "lights[" + std::to_string(i) + "]";
        if (!isFiniteNonNegative(l.color)) fail(name + " colour " + str(l.color) + ": must be finite and >= 0");
        if (!(l.intensity >= 0.0) || !std::isfinite(l.intensity)) fail(name + " intensity: must be finite and >= 0");
        if (l.type == Light::Type::Directional && !(l.direction.length() > 0.0 && std::isfinite(l.direction.sum()))) {
            fail(name + " direction " + str(l.direction) + ": must be a finite, non-zero vector");
        }
        if (l.type == Light::Type::Point && !std::isfinite(l.position.sum())) {
            fail(name + " position " + str(l.position) + ": must be finite");
        }
    }
    if (transferFunction) {
        transferFunction->validate("transfer_function");
        if (positive(ambient) || !lights.empty()) {
            fail("transfer_function: a transfer-function scene is emission-absorption; remove lights and ambient");
        }
    }
}

EffectSet
VolumeScene::effects() const
{
    EffectSet e;
    const Medium& m = medium;
    const openvdb::Vec3d sigmaT = (m.sigmaA + m.sigmaS) * m.densityScale;
    e.transfer = bool(transferFunction);
    e.chromatic = !e.transfer && !(sigmaT[0] == sigmaT[1] && sigmaT[1] == sigmaT[2]);
    if (e.transfer) return e;  // extinction and source both come from the function
    const bool scatters = positive(m.sigmaS) && m.densityScale > 0.0;
    for (const Light& l : lights) e.lights = e.lights || (scatters && l.intensity > 0.0 && positive(l.color));
    if (fieldRole == FieldRole::Emission) e.emission = m.emissionScale > 0.0 && positive(m.emissionColor);
    if (fieldRole == FieldRole::Temperature) e.emission = m.blackbody->intensity > 0.0;
    e.constant = m.source != openvdb::Vec3d(0.0) || (scatters && positive(ambient));
    // The colour tints scattering and emission; with neither there is nothing to tint.
    e.tint = bool(color) && (e.lights || e.emission || (scatters && positive(ambient)));
    return e;
}

std::string
EffectSet::describe(const VolumeScene& scene) const
{
    if (transfer) return "transfer function (extinction and source)";
    std::string s = chromatic ? "absorption (RGB)" : "absorption";
    if (emission) {
        const bool temperature = scene.fieldRole == VolumeScene::FieldRole::Temperature;
        s += std::string(", emission (") + (temperature ? "temperature '" : "grid '") +
             (scene.field->gridName().empty() ? scene.field->label() : scene.field->gridName()) + "'" +
             (temperature ? ", blackbody)" : ")");
    }
    if (lights) {
        int n = 0;
        for (const Light& l : scene.lights) n += l.intensity > 0.0 && positive(l.color);
        s += ", single scattering (" + std::to_string(n) + (n == 1 ? " light)" : " lights)");
    }
    if (constant) {
        if (scene.medium.source != openvdb::Vec3d(0.0)) s += ", constant source";
        if (positive(scene.ambient) && positive(scene.medium.sigmaS)) s += ", ambient";
    }
    if (tint) s += ", colour grid '" + scene.color->getName() + "'";
    return s;
}

openvdb::CoordBBox
VolumeScene::valueVoxels() const
{
    openvdb::CoordBBox box = density.valueVoxels();
    if (field) box.expand(field->valueVoxels());
    return box;
}

} // namespace zeta
