#pragma once
/// @file emission_run.h
/// @brief A run of one ray's lattice samples through a grey emitting medium, as the SIMD
/// product/sum kernel takes it: plain data, so that its translation units (compiled for AVX2
/// or AVX-512) include nothing else.

#include "simd/brick_run.h"

namespace zeta {

/// @brief OpticalTable's phi as the kernel reads it: 1 - zeta(x) = x (phi[i] + (phi[i+1] -
/// phi[i]) f), u = x invH = i + f, for steps of depth 0 <= x < thinDepth (TableZeta's thin
/// steps inside the table's range).
struct OpacityTableView {
    const double* phi;
    double invH;
    int last;          ///< index of the last interval
    double thinDepth;  ///< steps at or past it leave the kernel (a thick step: one exp)
};

/// @brief ValueTable<Vec3d>'s nodes as the kernel reads them: three doubles a node.
struct EmissionTableView {
    const double* rgb;
    double lo, invH;
    int last;  ///< index of the last interval
};

/// @brief Samples k0 .. k0 + n - 1 of a ray (density.k0, density.n) through the medium
/// sigma_t = sigma * density, emission j = emission(field) (field: the field's bricks; a null
/// table: the density's value), and a constant radiance per unit extinction.
/// @details Each step adds g = j * ew + source * w, with the riemann rule's ew = dt (1 -
/// zeta) / x and w = 1 - zeta, or Max's ew = dt and w = x (quadrature.h).
struct EmissionRun {
    BrickRun density;
    BrickTable field;          ///< entries null: the emission table reads the density
    OpacityTableView opacity;
    EmissionTableView emission;
    bool emits = true;         ///< false: no j term (a constant source alone)
    bool maxRule = false;      ///< Max's g, else riemann's
    double sigma = 0.0;        ///< extinction per unit density, per world unit
    double source[3] = {};     ///< radiance per unit extinction (a constant source, the ambient)
    double minTransmittance = 0.0;    ///< the ray stops after the sample that takes T below it
    double flushTransmittance = 0.0;  ///< T below it becomes 0 (BasicRayResult's flush)
};

/// @brief What the ray holds front to back: BasicRayResult<double>'s C, T and alpha.
struct EmissionRay {
    double C[3];
    double T;
    double alpha;
};

/// @brief How a run ended: after @a taken samples, all of it, or stopped (T fell below the
/// minimum at sample taken - 1), or blocked before a group of samples one of which the kernel
/// cannot serve: a block without a filled brick in either table, or a step outside the
/// opacity table (negative, thick, NaN).
struct EmissionRunEnd {
    int taken = 0;
    bool stopped = false;
    bool blocked = false;
};

/// The SIMD product/sum of a run; updates @a ray.
using MarchEmissionRun = EmissionRunEnd (*)(const EmissionRun& run, EmissionRay& ray);

/// The AVX2 (4 lanes) and AVX-512 (8 lanes) forms; call only where the CPU has them (simd_level.h).
EmissionRunEnd marchEmissionRunAvx2(const EmissionRun& run, EmissionRay& ray);
EmissionRunEnd marchEmissionRunAvx512(const EmissionRun& run, EmissionRay& ray);

} // namespace zeta
