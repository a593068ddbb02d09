#pragma once
/// @file cell_march.h
/// @brief The exact rule for the nearest sampler: voxel by voxel, no step.
///
/// Under the nearest convention the density is constant on each voxel's cell
/// [i - 1/2, i + 1/2)^3. A voxel-level DDA over the ray shifted by +1/2 (where those cells
/// are the integer cells) gives the exact length of the ray in each cell, so per crossing
///     zeta = exp(-sigma_t * length),   g = L (1 - zeta)
/// integrates the piecewise-constant field exactly, in closed form. Gaps between spans hold
/// the background value over their exact length.

#include "integrate/ray_march.h"

#include <openvdb/math/DDA.h>
#include <openvdb/math/Ray.h>

namespace zeta {

/// @brief Integrate one ray cell by cell. @a density is the nearest sampler (index position ->
/// density); it is read at the midpoint of each crossing, which lies inside the cell.
template <typename SpansT, typename DensityF>
RayResult
marchRayCells(const RayLattice& ray, SpansT&& spans, DensityF&& density, const EmissionAbsorption& m)
{
    using Ray = openvdb::math::Ray<double>;
    RayResult r;
    // Why +0.0 for zero components: the DDA divides by them; -0.0 would give -inf steps.
    openvdb::Vec3d dir = ray.dir;
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0) dir[a] = 0.0;
    }
    const Ray shifted(ray.entry + openvdb::Vec3d(0.5), dir, 0.0, ray.length);

    double tDone = 0.0;  // integrated up to here
    auto piece = [&](double t0, double t1, double v) {
        const double x = m.sigmaPerValue * v * (t1 - t0);
        r.addStep<RiemannRule>(x, -std::expm1(-x), std::exp(-x), m.Le);
        return r.T < m.minTransmittance;
    };
    while (auto span = spans.next()) {
        ++r.spans;
        const double a = std::max(span->t0, tDone), b = std::min(span->t1, ray.length);
        if (!(b > a)) continue;
        r.spanLength += b - a;
        if (a > tDone && piece(tDone, a, m.backgroundValue)) return r.terminated = true, r;
        openvdb::math::DDA<Ray, 0> dda(shifted, a, b);
        do {
            const double t0 = dda.time(), t1 = std::min(dda.next(), b);
            if (t1 > t0) {
                ++r.samples;
                if (piece(t0, t1, density(ray.at(0.5 * (t0 + t1))))) return r.terminated = true, r;
            }
        } while (dda.step());
        tDone = b;
    }
    if (ray.length > tDone) r.terminated = piece(tDone, ray.length, m.backgroundValue);
    return r;
}

} // namespace zeta
