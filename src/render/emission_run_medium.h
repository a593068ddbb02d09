#pragma once
/// @file emission_run_medium.h
/// @brief The grey emitting medium of the sparse trilinear path, marching its runs of
/// lattice samples in SIMD (simd/emission_run.h): absorption with emission from a field or
/// from the density's table, and the constant terms; riemann's rule, or Max's for a constant
/// source. A group the kernel cannot serve (a brick not filled yet, a tile, a thick step)
/// takes the scalar medium one sample at a time, which fills the bricks it reaches.

#include "integrate/quadrature.h"
#include "integrate/ray_march.h"
#include "integrate/scene_medium.h"
#include "simd/emission_run.h"
#include "vdb/leaf_bricks.h"
#include "vdb/samplers.h"

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace zeta {

/// Where an emitting medium's j comes from.
enum class EmissionSource { None, Field, Density };

/// @brief What every run of a render shares: the tables and the medium's constants.
/// @param field  the field's bricks (Field), else null
/// @param j      the emission table (Field, Density), else null
/// @param source radiance per unit extinction of every step (constant source + ambient)
/// @param zeta   must read a table: zeta.table set and zeta.thickStepDepth > 0
inline EmissionRun
emissionRunOf(const LeafBricks& density, const LeafBricks* field, const TableZeta& zeta,
              const ValueTable<openvdb::Vec3d>* j, double sigma, const openvdb::Vec3d& source)
{
    EmissionRun run{};
    run.density = BrickRun{density.table(), {}, {}, 0.0, 0.0, 0, 0};
    if (field) run.field = field->table();
    const OpticalTable& table = *zeta.table;
    run.opacity = {table.phiNodes(), table.inverseSpacing(), table.size() - 1,
                   std::min(zeta.thickStepDepth, table.maxDepth())};
    run.emits = j != nullptr;
    if (j) {
        static_assert(sizeof(openvdb::Vec3d) == 3 * sizeof(double), "the table's nodes read as doubles");
        run.emission = {j->nodes()->asPointer(), j->lo(), j->inverseSpacing(), j->intervals() - 1};
    }
    run.sigma = sigma;
    for (int ch = 0; ch < 3; ++ch) run.source[ch] = source[ch];
    run.flushTransmittance = BasicRayResult<double>::kFlushTransmittance;
    return run;
}

/// @brief SceneMedium's grey form with marchSamples (ray_march.h's contract) in SIMD. One
/// per thread.
template <EmissionSource Source, bool Constant>
class EmissionRunMedium;

namespace detail {

template <EmissionSource Source>
using EmissionTermOf =
    std::conditional_t<Source == EmissionSource::Field, FieldEmission<TrilinearSampler<BrickVoxels>>,
                       std::conditional_t<Source == EmissionSource::Density, DensityEmission, NoEmission>>;

template <EmissionSource Source, bool Constant>
using ScalarEmissionMedium = SceneMedium<TrilinearSampler<BrickVoxels>, LinearExtinction<double>,
                                         EmissionTermOf<Source>, NoLights, Constant>;

} // namespace detail

template <EmissionSource Source, bool Constant>
class EmissionRunMedium : public detail::ScalarEmissionMedium<Source, Constant> {
public:
    using Scalar = detail::ScalarEmissionMedium<Source, Constant>;

    /// @param scalar the same medium one sample at a time
    /// @param run    the tables and constants of every run (its BrickRun's ray is set per run)
    /// @param march  the SIMD form (simd_level.h), not null
    EmissionRunMedium(Scalar scalar, const EmissionRun& run, MarchEmissionRun march)
        : Scalar(std::move(scalar)), mRun(run), mMarch(march)
    {
    }

    /// @brief Samples [k0, k1) of @a ray added to @a r front to back, as integrateRay's
    /// scalar loop adds them; true if the ray stopped (T below @a minTransmittance).
    /// @details @a zeta must be the table the run's opacity view reads (the kernel chooser's check).
    template <typename RuleT, typename ZetaT>
    bool marchSamples(const RayLattice& ray, std::int64_t k0, std::int64_t k1, const ZetaT& zeta,
                      double minTransmittance, BasicRayResult<double>& r)
    {
        EmissionRun run = mRun;
        run.density.entry[0] = ray.entry[0], run.density.entry[1] = ray.entry[1], run.density.entry[2] = ray.entry[2];
        run.density.dir[0] = ray.dir[0], run.density.dir[1] = ray.dir[1], run.density.dir[2] = ray.dir[2];
        run.density.dt = ray.dt;
        run.density.offset = ray.offset;
        run.maxRule = std::is_same_v<RuleT, MaxRule>;
        run.minTransmittance = minTransmittance;
        NoAovs none;
        std::int64_t k = k0;
        while (k < k1) {
            run.density.k0 = k;
            run.density.n = int(std::min(k1 - k, kMaxBrickRunSamples));
            EmissionRay state{{r.C[0], r.C[1], r.C[2]}, r.T, r.alpha};
            const EmissionRunEnd end = mMarch(run, state);
            r.C = openvdb::Vec3d(state.C[0], state.C[1], state.C[2]);
            r.T = state.T;
            r.alpha = state.alpha;
            k += end.taken;
            r.samples += std::uint64_t(end.taken);
            if (end.stopped) return true;
            if (!end.blocked) continue;
            // A group the kernel cannot serve, through the scalar medium.
            for (const std::int64_t stop = std::min(k1, k + kMaxBrickRunLanes); k < stop; ++k) {
                ++r.samples;
                if (detail::marchSample<RuleT>(r, static_cast<Scalar&>(*this), ray, k, zeta, minTransmittance, none)) {
                    return true;
                }
            }
        }
        return false;
    }

private:
    EmissionRun mRun;
    MarchEmissionRun mMarch;
};

} // namespace zeta
