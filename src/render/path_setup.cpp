#include "render/path_setup.h"

#include "core/format.h"
#include "integrate/spectrum.h"

namespace zeta {

bool
scatters(const VolumeScene& scene)
{
    const Medium& m = scene.medium;
    return maxChannel(m.sigmaS * m.densityScale) > 0.0;
}

void
pathMatricesOf(KernelContext& c, const openvdb::math::MapBase& map)
{
    for (int a = 0; a < 3; ++a) {
        openvdb::Vec3d e(0.0);
        e[a] = 1.0;
        const openvdb::Vec3d toIndex = map.applyInverseJacobian(e), toWorld = map.applyJacobian(e);
        for (int r = 0; r < 3; ++r) {
            c.worldToIndex(r, a) = toIndex[r];
            c.indexToWorld(r, a) = toWorld[r];
        }
    }
}

std::unique_ptr<MajorantGrid>
makeMajorants(KernelContext& c, const VolumeScene& scene)
{
    // Why a floor: delta tracking finds emission only at its tentative collisions, and an
    // emitting cube without extinction would have none; one a voxel on average finds it there.
    const double floor = 1.0 / scene.density.minVoxelSize();
    const openvdb::FloatTree* emitting = c.field ? &c.field->tree() : nullptr;
    const bool everywhere = c.field && c.backgroundEmission != openvdb::Vec3d(0.0);
    auto grid = std::make_unique<MajorantGrid>(scene.density.grid().tree(), c.sigmaPerValue[0], c.box, emitting,
                                               floor, everywhere);
    c.majorants = grid->view();
    return grid;
}

std::string
pathEffects(std::string described, const VolumeScene& scene, const RenderSettings& s)
{
    if (!scatters(scene) || s.path.maxBounces == 0) return described;
    const std::string bounces = "up to " + str(s.path.maxBounces) + (s.path.maxBounces == 1 ? " bounce" : " bounces");
    const std::string single = ", single scattering (";
    const std::size_t at = described.find(single);
    if (at == std::string::npos) {
        described += ", multiple scattering (no lights, " + bounces + ")";
    } else {
        described.replace(at, single.size(), ", multiple scattering (");
        described.insert(described.find(')', at), ", " + bounces);
    }
    if (s.background != openvdb::Vec3d(0.0)) described += ", the background as a light";
    return described;
}

std::vector<std::pair<std::string, std::string>>
integratorMetadata(const RenderSettings& s)
{
    std::vector<std::pair<std::string, std::string>> md{{"zeta:integrator", std::string(nameOf(s.integrator))}};
    if (s.integrator == Integrator::Path) {
        const PathTracing& p = s.path;
        md.emplace_back("zeta:paths",
                        str(p.spp) + " a pixel" +
                            (p.tolerance > 0.0 ? ", doubled until the standard error <= " + str(p.tolerance) : "") +
                            ", at most " + str(p.maxBounces) + " bounces, seed " + str(s.seed));
    }
    return md;
}

} // namespace zeta
