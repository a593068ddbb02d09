#pragma once
/// @file kernels.h
/// @brief The kernel families render() chooses from, one translation unit each.

#include "integrate/quadrature.h"
#include "render/kernel.h"
#include "render/volume_scene.h"

namespace zeta {

/// @brief No lights: absorption, emission from a field, a constant source, grey or RGB;
/// every rule (linear and exact for the grey constant-source model only).
RenderStats runEmissionAbsorption(const KernelContext& c, const EffectSet& e, Quadrature rule, bool aovs);

/// @brief Single scattering (riemann), grey or RGB extinction, each light with its shadow
/// rays or cache; emission, the colour grid and the constant terms ride along.
RenderStats runSingleScattering(const KernelContext& c, const EffectSet& e);

/// @brief --integrator path: Monte Carlo path tracing of a grey-extinction medium, scattering
/// (@a scatters) or not, with next-event estimation where the scene has lights that shine,
/// emission from a field or the density (path_kernel.h).
RenderStats runPathTracing(const KernelContext& c, const EffectSet& e, bool scatters);

namespace detail {
/// The two halves of runPathTracing, one translation unit each.
RenderStats runAbsorbingPaths(const KernelContext& c, EmissionKind emission);
RenderStats runScatteringPaths(const KernelContext& c, bool lights, EmissionKind emission);
} // namespace detail

/// @brief A transfer function: extinction and source from the density (riemann).
RenderStats runTransferFunction(const KernelContext& c, bool aovs);

} // namespace zeta
