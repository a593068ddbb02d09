#include "vdb/dense_grid.h"

#include "core/parallel_for.h"
#include "zeta/error.h"

#include <tbb/blocked_range.h>

#include <string>

namespace zeta {

DenseGrid::DenseGrid(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box)
    : mBox(box), mDim(box.empty() ? openvdb::Coord(0) : box.dim()), mBackground(grid.background())
{
    const std::size_t count = box.empty() ? 0 : std::size_t(mDim.x()) * mDim.y() * mDim.z();
    if (count > kMaxVoxels) {
        throw InputError("grid '" + grid.getName() + "': the dense reference needs " + std::to_string(count) +
                         " voxels, more than the " + std::to_string(kMaxVoxels) + " it may hold");
    }
    mValues.resize(count);
    if (count == 0) return;

    // One z-slab per task; each task reads through its own accessor.
    parallelFor(tbb::blocked_range<int>(0, mDim.z()), [&](const tbb::blocked_range<int>& r) {
        openvdb::tree::ValueAccessor<const openvdb::FloatTree> acc(grid.tree());
        for (int z = r.begin(); z < r.end(); ++z) {
            for (int y = 0; y < mDim.y(); ++y) {
                float* row = &mValues[(std::size_t(z) * mDim.y() + y) * mDim.x()];
                for (int x = 0; x < mDim.x(); ++x) row[x] = acc.getValue(mBox.min().offsetBy(x, y, z));
            }
        }
    });
}

} // namespace zeta
