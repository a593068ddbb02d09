#pragma once
/// @file optical_table.h
/// @brief Per-step opacity 1 - zeta of a voxel value for a fixed step, without an exp.

#include "core/hot_inline.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace zeta {

/// @brief Tabulates 1 - zeta(x) = 1 - exp(-x) as x * phi(x), phi(x) = (1 - exp(-x)) / x.
/// @details x = tau * dt is the optical depth of one step; it is linear in the voxel value,
/// so it is computed exactly and only phi, smooth and close to 1 - x/2 near 0, is
/// interpolated. Hence 1 - zeta keeps its relative precision however small x is (never
/// 1 minus a rounded zeta), and the interpolation error is at most h^2/24 for node spacing h.
/// Beyond kMaxTabulatedDepth the step is opaque to double precision and answers exactly.
class OpticalTable {
public:
    /// Past this per-step optical depth, exp(-x) < 4.3e-18: no table needed.
    static constexpr double kMaxTabulatedDepth = 40.0;

    /// @param maxDepth largest per-step optical depth expected (sigma_t max * dt); > 0
    /// @param size number of intervals
    OpticalTable(double maxDepth, int size);

    /// 1 - exp(-x) for x >= 0.
    ZETA_HOT_INLINE double oneMinusZeta(double x) const
    {
        if (!(x < mMaxX)) return -std::expm1(-x);
        const double u = x * mInvH;
        // min(): u may round up to size() when x is just below mMaxX.
        const int i = std::min(int(u), mLast);
        const double f = u - i;
        return x * (mPhi[i] + (mPhi[i + 1] - mPhi[i]) * f);
    }

    int size() const { return int(mPhi.size()) - 1; }
    /// The nodes of phi, size() + 1 of them, and the node spacing's inverse (the SIMD kernels' view).
    const double* phiNodes() const { return mPhi.data(); }
    double inverseSpacing() const { return mInvH; }
    double maxDepth() const { return mMaxX; }

    /// phi(x) = (1 - exp(-x)) / x, with phi(0) = 1.
    static double phi(double x) { return x == 0.0 ? 1.0 : -std::expm1(-x) / x; }

private:
    double mMaxX, mInvH;
    int mLast;  ///< index of the last interval
    std::vector<double> mPhi;
};

} // namespace zeta
