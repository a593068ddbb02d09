#pragma once
/// @file path_setup.h
/// @brief What render() adds to a kernel context for --integrator path: the majorants, the
/// index <-> world matrices of path directions, and the image's metadata of the paths.

#include "render/kernel_context.h"
#include "render/volume_scene.h"
#include "vdb/majorant_grid.h"
#include "zeta/settings.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

/// Whether the scene's medium scatters: its paths continue past their real collisions.
bool scatters(const VolumeScene& scene);

/// The index image of a world vector and the world image of an index vector (affine maps).
void pathMatricesOf(KernelContext& c, const openvdb::math::MapBase& map);

/// @brief The majorants of the density's grey extinction over c.box, with the emission floor
/// (one tentative collision a voxel) where c.field may emit; c.majorants views them.
std::unique_ptr<MajorantGrid> makeMajorants(KernelContext& c, const VolumeScene& scene);

/// @brief EffectSet::describe's @a described as paths take it: "multiple scattering (1 light,
/// up to 64 bounces)" for its single scattering, the background as a light.
std::string pathEffects(std::string described, const VolumeScene& scene, const RenderSettings& s);

/// The EXR attributes of the settings' integrator: "zeta:integrator", and "zeta:paths" for path.
std::vector<std::pair<std::string, std::string>> integratorMetadata(const RenderSettings& s);

} // namespace zeta
