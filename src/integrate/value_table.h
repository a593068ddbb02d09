#pragma once
/// @file value_table.h
/// @brief A function of one voxel value tabulated for the hot loop: linear between nodes,
/// held at the end values beyond the range.

#include <algorithm>
#include <cmath>
#include <vector>

namespace zeta {

/// @brief f(v) at @a size + 1 evenly spaced nodes over [lo, hi], read by linear interpolation.
/// @tparam T double or Vec3d
/// @details Why a table: blackbody colour and transfer functions cost an integral or a
/// search per evaluation; the march reads them once per sample. The interpolation error is
/// at most h^2/8 max|f''| for node spacing h, and zero for a linear f.
template <typename T>
class ValueTable {
public:
    /// The zero function.
    ValueTable() : mValues(2, T(0.0)) {}
    /// @param f callable double -> T, evaluated size + 1 times here and never again
    template <typename F>
    ValueTable(double lo, double hi, int size, F&& f) : mLo(lo), mLast(std::max(1, size) - 1)
    {
        const int n = std::max(1, size);
        // A degenerate range holds one value; any positive width keeps the index finite.
        const double width = hi > lo ? hi - lo : 1.0;
        mInvH = n / width;
        mValues.reserve(std::size_t(n) + 1);
        for (int i = 0; i <= n; ++i) mValues.push_back(f(lo + width * i / n));
    }

    T operator()(double v) const
    {
        const double u = (v - mLo) * mInvH;
        if (!(u > 0.0)) return mValues.front();  // also NaN: the low end
        const int i = std::min(int(u), mLast);
        const double f = std::min(u - i, 1.0);
        return mValues[i] + (mValues[i + 1] - mValues[i]) * f;
    }

    /// The nodes, intervals() + 1 of them; the range's low end; the node spacing's inverse
    /// (the SIMD kernels' view).
    const T* nodes() const { return mValues.data(); }
    int intervals() const { return mLast + 1; }
    double lo() const { return mLo; }
    double inverseSpacing() const { return mInvH; }

private:
    double mLo = 0.0, mInvH = 1.0;
    int mLast = 0;
    std::vector<T> mValues;
};

} // namespace zeta
