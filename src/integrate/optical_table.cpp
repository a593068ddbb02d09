#include "integrate/optical_table.h"

#include <algorithm>

namespace zeta {

OpticalTable::OpticalTable(double maxDepth, int size)
{
    // A table of zero width still answers through the exact branch.
    mMaxX = std::clamp(maxDepth, 0.0, kMaxTabulatedDepth);
    const int n = std::max(1, size);
    mInvH = mMaxX > 0.0 ? n / mMaxX : 0.0;
    mLast = n - 1;
    mPhi.resize(std::size_t(n) + 1);
    for (int i = 0; i <= n; ++i) mPhi[i] = phi(mMaxX * i / n);
}

} // namespace zeta
